#version 450
// 14.2's contour-fin vertex shader: eye-space position (mv only: the geometry shader
// projects), eye-space normal n = nm * normal and v = normalize(eye - p), the eye at the
// eye-space origin.
#include "contour.glsl"

layout(location = 0) in vec3 position;
layout(location = 2) in vec3 normal;
layout(location = 0) out vec3 n;
layout(location = 1) out vec3 v;

void main() {
    vec4 p = fins.mv * vec4(position, 1.0);
    gl_Position = p;
    n = transpose(inverse(mat3(fins.mv))) * normal;
    v = normalize(-p.xyz);
}
