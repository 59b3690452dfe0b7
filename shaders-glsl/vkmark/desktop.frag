#version 450
// vkmark desktop: the window (or background) texture as it is; windows are alpha-blended by
// their pipeline.
layout(set = 0, binding = 1) uniform sampler2D tex;
layout(location = 0) in vec2 vTex;
layout(location = 0) out vec4 outColor;

void main() {
    outColor = texture(tex, vTex);
}
