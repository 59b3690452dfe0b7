#version 450
// vkmark's cube (kmscube): per-vertex diffuse from a point light at eye (2, 2, 20) times the
// vertex colour; the normal is used as given, not normalised (as vkmark does).
#include "vkmark/model.glsl"

layout(location = 0) in vec4 position;
layout(location = 1) in vec4 color;
layout(location = 2) in vec3 normal;
layout(location = 0) out vec4 vColor;

void main() {
    gl_Position = frame.mvp * position;
    vec3 n = mat3(frame.mv) * normal;
    vec4 p4 = frame.mv * position;
    vec3 p = p4.xyz / p4.w;
    vec3 l = normalize(vec3(2.0, 2.0, 20.0) - p);
    vColor = vec4(max(0.0, dot(n, l)) * color.rgb, 1.0);
}
