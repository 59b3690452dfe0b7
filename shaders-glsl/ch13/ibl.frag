#version 450
// Image-based lighting (13.16) of a mesh by its environment: diffuse from (a) the irradiance
// cube map or (b) nine spherical-harmonic coefficients (13.17), and specular (c) from the
// pre-filtered environment mip chain, lod = roughness * (levels - 1), weighted by Schlick's
// Fresnel term. All three maps come from compute passes (ch13/*.comp).
#include "sh.glsl"
#include "tonemap.glsl"

// The diffuse source (0 irradiance map, 1 SH) is a specialization constant, not a uniform: a
// branch on a uniform makes lavapipe recompile the shader whenever its buffer is rebound.
layout(constant_id = 0) const int DIFFUSE_SOURCE = 0;

layout(set = 0, binding = 0) uniform Ibl {
    vec4 sh[9];          // radiance SH coefficients (rgb), bands 0-2
    mat4 eyeToWorld;     // rotates eye-space vectors back to the world
    vec4 albedo;         // rgb: diffuse colour; a: specular weight
    vec4 params;         // x: diffuse source (as DIFFUSE_SOURCE, for reports), y: roughness,
                         // z: prefiltered mip levels, w: exposure
    vec4 f0;             // rgb: Fresnel reflectance at normal incidence; a: diffuse weight
} ibl;
layout(set = 0, binding = 1) uniform samplerCube irradianceMap;
layout(set = 0, binding = 2) uniform samplerCube prefiltered;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

const float PI = 3.14159265;

void main() {
    vec3 n = normalize(vNormalEye);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 v = normalize(-vPosEye);
    mat3 toWorld = mat3(ibl.eyeToWorld);
    vec3 nw = normalize(toWorld * n);
    vec3 rw = normalize(toWorld * reflect(-v, n));
    vec3 irradiance;
    if (DIFFUSE_SOURCE == 0) {
        irradiance = texture(irradianceMap, nw).rgb;
    } else {
        vec3 c[9];
        for (int i = 0; i < 9; ++i) {
            c[i] = ibl.sh[i].rgb;
        }
        irradiance = max(sh9_irradiance(c, nw), vec3(0.0));
    }
    vec3 diffuse = ibl.f0.a * ibl.albedo.rgb / PI * irradiance;
    float cosv = max(dot(n, v), 0.0);
    vec3 fresnel = ibl.f0.rgb + (1.0 - ibl.f0.rgb) * pow(1.0 - cosv, 5.0);
    float lod = ibl.params.y * (ibl.params.z - 1.0);
    vec3 specular = ibl.albedo.a * fresnel * textureLod(prefiltered, rw, lod).rgb;
    color = vec4(tonemap((diffuse + specular) * ibl.params.w), 1.0);
}
