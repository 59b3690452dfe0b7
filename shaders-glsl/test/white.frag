#version 450
// Opaque white (coverage tests: only which samples are covered matters).
layout(location = 0) out vec4 o_color;

void main() {
    o_color = vec4(1.0);
}
