#version 450
layout(set = 0, binding = 1) uniform sampler2D tex;
layout(location = 0) in vec4 vColor;
layout(location = 1) in vec2 vTex;
layout(location = 0) out vec4 outColor;

void main() {
    outColor = texture(tex, vTex) * vColor;
}
