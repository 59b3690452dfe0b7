#version 450
// Light pre-pass (16.14), geometry pass 1: the small G-buffer of Fig. 16.36, one RGBA16F
// target: z_eye, the two-component normal of Fig. 16.34 (deferred.glsl) and the specular
// power the light pass needs for (16.32).
#include "deferred.glsl"
#include "ch16/scene-material.glsl"

layout(location = 0) in vec3 vNormalEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) flat in uint vMaterial;
layout(location = 3) in vec3 vPosEye;

layout(location = 0) out vec4 outG;

void main() {
    vec3 albedo;
    float ks, power;
    sceneMaterial(vMaterial, vTex, albedo, ks, power);
    outG = vec4(vPosEye.z, encodeNormal(normalize(vNormalEye)), power);
}
