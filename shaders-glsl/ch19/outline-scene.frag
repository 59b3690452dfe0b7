#version 450
// The outlines technique's scene pass: the knot toon- or Gooch-shaded (common/npr.glsl) into
// target 0, and into target 1 the unit eye-space normal and z_eye for the edge pass
// (the background keeps the clear value, z_eye = 0).
#include "npr.glsl"

layout(constant_id = 0) const int SHADING = 0;   // 0 toon, 1 Gooch

layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: the light in eye space
} material;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;
layout(location = 1) out vec4 normalDepth;

void main() {
    vec3 n = normalize(vNormalEye);
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 v = normalize(-vPosEye);
    vec3 h = normalize(l + v);
    vec3 c;
    if (SHADING == 0) {
        float diff = toonDiffuse(dot(n, l));
        float spec = toonSpecular(pow(max(dot(n, h), 0.0), 50.0));
        c = diff * vec3(1.0, 0.9, 0.0) + spec * vec3(1.0);
    } else {
        c = gooch(dot(n, l), dot(n, h), vec3(0.6), 0.45, 0.45, 70.0, false);
    }
    color = vec4(c, 1.0);
    normalDepth = vec4(n, vPosEye.z);
}
