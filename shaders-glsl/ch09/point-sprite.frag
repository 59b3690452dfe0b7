#version 450
// 9.13: every channel, alpha included, is the sprite texture's red at gl_PointCoord (Vulkan's
// origin is the sprite's upper-left corner); blending SRC_ALPHA, ONE_MINUS_SRC_ALPHA.
layout(set = 0, binding = 0) uniform sampler2D image;
layout(location = 0) out vec4 color;

void main() {
    color = vec4(texture(image, gl_PointCoord).r);
}
