#version 450
// 8.1.2: positions only; each object's model-view-projection is pushed per draw.
layout(push_constant) uniform Object {
    mat4 mvp;
} object;
layout(location = 0) in vec3 position;

void main() {
    gl_Position = object.mvp * vec4(position, 1.0);
}
