// Shared body of the G-buffer writers (16.13, Figs. 16.31-16.34): the material of each surface.
#include "deferred.glsl"

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 3) flat in uint vMaterial;

// Material 0: the knot (G-buffer C's ks = 0.7, power 70); 1: the ground, a checkerboard of
// unit squares in world x/z (its texcoords are world x/z, see deferred.rs).
void material(out vec3 albedo, out float ks, out float power) {
    if (vMaterial == 0u) {
        albedo = vec3(0.9, 0.82, 0.65);
        ks = DEFERRED_KS;
        power = DEFERRED_POWER;
    } else {
        ivec2 cell = ivec2(floor(vTex));
        albedo = ((cell.x + cell.y) & 1) == 0 ? vec3(0.75) : vec3(0.35);
        ks = 0.3;
        power = 20.0;
    }
}
