#version 450
// Light pre-pass (16.14), geometry pass 2: the scene again, its depth test EQUAL against pass
// 1's depth (read-only), each surface's material applied to the light buffer at its pixel:
// diffuse = albedo * (ambient + L_rgb); specular (16.33) S = chromaticity * L_a with (16.34)
// chromaticity = L_rgb / lum(L_rgb), times k_s. SHOW: 0 the image, 1 the light buffer's
// L_rgb, 2 the specular term.
#include "deferred.glsl"
#include "ch16/scene-material.glsl"

layout(constant_id = 0) const int SHOW = 0;
layout(set = 0, binding = 0) uniform sampler2D lightBuffer;

layout(location = 0) in vec3 vNormalEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) flat in uint vMaterial;
layout(location = 3) in vec3 vPosEye;

layout(location = 0) out vec4 outColor;

const vec3 LUM = vec3(0.27, 0.67, 0.06);

void main() {
    vec3 albedo;
    float ks, power;
    sceneMaterial(vMaterial, vTex, albedo, ks, power);
    vec4 L = texelFetch(lightBuffer, ivec2(gl_FragCoord.xy), 0);
    float lum = dot(L.rgb, LUM);
    vec3 chroma = lum > 0.0 ? L.rgb / lum : vec3(0.0);
    vec3 specular = ks * chroma * L.a;
    vec3 c = albedo * DEFERRED_AMBIENT + albedo * L.rgb + specular;
    if (SHOW == 1) {
        c = L.rgb;
    } else if (SHOW == 2) {
        c = specular;
    }
    outColor = vec4(c, 1.0);
}
