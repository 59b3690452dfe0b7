// The G-buffer writers (16.13, Figs. 16.31-16.34), one per layout (LAYOUT_A/B/C): the material of
// each surface and what the geometry pass stores. TRANSPARENT: the transparent surface of the
// book's transparency trick, drawn after the opaque scene on odd rows only, its alpha kept in
// the G-buffer (A and B: the normal target's free w; C: the k_s channel as -alpha).
#include "deferred.glsl"
#include "ch16/scene-material.glsl"
#ifdef TRANSPARENT
#include "ch16/view.glsl"
#endif

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 3) flat in uint vMaterial;

// Material 0: the knot (G-buffer C's ks = 0.7, power 70); 1: the ground, a checkerboard of
// unit squares in world x/z (its texcoords are world x/z, see deferred.rs); the transparent
// surface: the View block's colour, TRANSPARENT_KS and TRANSPARENT_POWER.
void material(out vec3 albedo, out float ks, out float power) {
#ifdef TRANSPARENT
    albedo = view.transparent.rgb;
    ks = TRANSPARENT_KS;
    power = TRANSPARENT_POWER;
#else
    sceneMaterial(vMaterial, vTex, albedo, ks, power);
#endif
}

// This fragment's alpha: 1 on the opaque scene. The transparent surface discards its fragments
// on even rows (gl_FragCoord.y is row + 0.5, rows counted from the top in Vulkan), so there the
// opaque surface behind it stays in the G-buffer; odd rows hold the transparent surface.
float surfaceAlpha() {
#ifdef TRANSPARENT
    if ((int(gl_FragCoord.y) & 1) == 0) {
        discard;
    }
    return view.transparent.a;
#else
    return 1.0;
#endif
}

#if defined(LAYOUT_A)
layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec4 outNormal;
void main() {
    float alpha = surfaceAlpha();
    outPosition = vec4(vPosEye, 1.0);
    outNormal = vec4(normalize(vNormalEye), alpha);
}
#elif defined(LAYOUT_B)
layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outColor;
void main() {
    float alpha = surfaceAlpha();
    vec3 albedo;
    float ks, power;
    material(albedo, ks, power);
    outPosition = vec4(vPosEye, 1.0);
    outNormal = vec4(normalize(vNormalEye), alpha);
    outColor = vec4(albedo, power);
}
#elif defined(LAYOUT_C)
layout(location = 0) out vec4 outZNormal;
layout(location = 1) out vec4 outColor;
void main() {
    float alpha = surfaceAlpha();
    vec3 albedo;
    float ks, power;
    material(albedo, ks, power);
#ifdef TRANSPARENT
    // No free channel in layout C: k_s >= 0 means opaque, -alpha the transparent surface.
    float ksOrAlpha = -alpha;
#else
    float ksOrAlpha = ks;
#endif
    outZNormal = vec4(vPosEye.z, encodeNormal(normalize(vNormalEye)), ksOrAlpha);
    outColor = vec4(albedo, power);
}
#else
#error "define LAYOUT_A, LAYOUT_B or LAYOUT_C"
#endif
