#version 450
// 19.3 Gooch shading (19.1)-(19.2) with the book's constants (c = 0.6 grey, alpha = beta =
// 0.45, exponent 70), the vectors in eye space. WARM_TO_LIGHT 1 is the 1998 paper's weighting.
#include "npr.glsl"

layout(constant_id = 0) const int WARM_TO_LIGHT = 0;

layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: the light in eye space
    vec4 surface;    // rgb: c; w: the specular exponent p
    vec4 coolWarm;   // x: alpha, y: beta
} material;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 v = normalize(-vPosEye);
    vec3 h = normalize(l + v);
    vec3 c = gooch(dot(n, l), dot(n, h), material.surface.rgb, material.coolWarm.x,
                   material.coolWarm.y, material.surface.w, WARM_TO_LIGHT == 1);
    color = vec4(c, 1.0);
}
