#version 450
// The tessellation techniques' wireframe (polygon mode LINE): one colour.
layout(location = 0) out vec4 color;

void main() {
    color = vec4(0.95, 0.9, 0.6, 1.0);
}
