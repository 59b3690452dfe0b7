#version 450
// The rasterizer interpolates vColor across the triangle (perspective-correct; w = 1 here).
layout(location = 0) in vec3 vColor;
layout(location = 0) out vec4 color;

void main() {
    color = vec4(vColor, 1.0);
}
