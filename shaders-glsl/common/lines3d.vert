#version 450
// Line overlays in object space (wireframes, paths), transformed like the mesh they annotate.
#include "transform.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec3 color;
layout(location = 0) out vec3 vColor;

void main() {
    vColor = color;
    gl_Position = transform.mvp * vec4(position, 1.0);
}
