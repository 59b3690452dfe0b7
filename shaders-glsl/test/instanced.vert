#version 450
// Binding 0 per vertex: the corner of a unit quad; binding 1 per instance: its offset and
// color (location 3, also per instance, is not read: the pipeline leaves it disabled).
layout(location = 0) in vec2 corner;
layout(location = 1) in vec2 offset;
layout(location = 2) in vec4 color;
layout(location = 0) out vec4 v_color;

void main() {
    gl_Position = vec4(corner + offset, 0.0, 1.0);
    v_color = color;
}
