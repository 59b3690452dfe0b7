#version 450
// The kit's reflective shadow map (16.16): beside the depth, each texel's world normal and the
// flux it reflects as a secondary light: albedo * E * texelArea (an orthographic texel
// intercepts the same beam cross-section whatever the surface's slope). The normal faces the
// light (two-sided walls). Materials as common/gbuffer.frag's.
layout(set = 0, binding = 0) uniform Materials {
    vec4 albedo[8];
    vec4 second[8];
} materials;
layout(set = 0, binding = 1) uniform RsmLight {
    vec4 toLight;  // xyz unit direction to the light, w = E * texelArea
} rsmLight;

layout(location = 0) in vec3 vNormalWorld;
layout(location = 1) in vec3 vObject;
layout(location = 2) flat in uint vMaterial;

layout(location = 0) out vec4 outNormal;
layout(location = 1) out vec4 outFlux;

void main() {
    uint m = min(vMaterial, 7u);
    vec3 c = materials.albedo[m].rgb;
    vec4 b = materials.second[m];
    if (b.w > 0.0) {
        ivec2 cell = ivec2(floor(vObject.xz / b.w));
        if (((cell.x + cell.y) & 1) != 0) {
            c = b.rgb;
        }
    }
    vec3 n = normalize(vNormalWorld);
    if (dot(n, rsmLight.toLight.xyz) < 0.0) {
        n = -n;
    }
    outNormal = vec4(n, 1.0);
    outFlux = vec4(c * rsmLight.toLight.w, 1.0);
}
