#version 450
// 14.5, program 2's fragment stage: the interpolated vertex colour.
layout(location = 0) in vec3 vColor;
layout(location = 0) out vec4 color;

void main() {
    color = vec4(vColor, 1.0);
}
