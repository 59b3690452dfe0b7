#version 450
// Yellow particles, shaded from the floor (dark) to the top of the box (bright).
layout(location = 0) in vec3 boxPos;
layout(location = 0) out vec4 color;

void main() {
    float h = clamp((boxPos.y + 0.7) / 1.4, 0.0, 1.0);
    color = vec4(vec3(1.0, 1.0, 0.0) * (0.45 + 0.55 * h), 1.0);
}
