#version 450
// G-buffer B (Fig. 16.32): position, normal, and (diffuse colour, specular power).
#include "ch16/gbuffer.glsl"
layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outColor;
void main() {
    vec3 albedo;
    float ks, power;
    material(albedo, ks, power);
    outPosition = vec4(vPosEye, 1.0);
    outNormal = vec4(normalize(vNormalEye), 1.0);
    outColor = vec4(albedo, power);
}
