#version 450
// Draws what transform feedback captured: one vec4 clip-space position per vertex.
layout(location = 0) in vec4 position;

void main() {
    gl_Position = position;
}
