// The materials of the deferred scene (16.13), shared by deferred shading's G-buffer writers
// and light pre-pass (16.14): 0 the knot (G-buffer C's k_s = 0.7, power 70), 1 the ground, a
// checkerboard of unit squares in world x/z (its texcoords are world x/z, see deferred.rs).
// Needs deferred.glsl.
#ifndef ASHLAR_SCENE_MATERIAL_GLSL
#define ASHLAR_SCENE_MATERIAL_GLSL

void sceneMaterial(uint m, vec2 tex, out vec3 albedo, out float ks, out float power) {
    if (m == 0u) {
        albedo = vec3(0.9, 0.82, 0.65);
        ks = DEFERRED_KS;
        power = DEFERRED_POWER;
    } else {
        ivec2 cell = ivec2(floor(tex));
        albedo = ((cell.x + cell.y) & 1) == 0 ? vec3(0.75) : vec3(0.35);
        ks = 0.3;
        power = 20.0;
    }
}

#endif
