#version 450
// 14.6: the vertex stage of a tessellated draw only forwards each control point; the
// evaluation stage transforms the generated points.
layout(location = 0) in vec3 position;

void main() {
    gl_Position = vec4(position, 1.0);
}
