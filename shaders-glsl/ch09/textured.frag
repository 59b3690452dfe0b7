#version 450
// 9.10: the knot's color is the texture sampled at texcoord * (1, 4), repeat addressing.
layout(set = 0, binding = 0) uniform Material {
    vec4 repeat;
} material;
layout(set = 0, binding = 1) uniform sampler2D image;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    color = vec4(texture(image, vTex * material.repeat.xy).rgb, 1.0);
}
