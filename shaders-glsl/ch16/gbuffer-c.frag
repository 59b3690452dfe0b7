#version 450
// G-buffer C (Fig. 16.34): (z_eye, two-component normal, ks) and (diffuse colour, power).
#include "ch16/gbuffer.glsl"
layout(location = 0) out vec4 outZNormal;
layout(location = 1) out vec4 outColor;
void main() {
    vec3 albedo;
    float ks, power;
    material(albedo, ks, power);
    outZNormal = vec4(vPosEye.z, encodeNormal(normalize(vNormalEye)), ks);
    outColor = vec4(albedo, power);
}
