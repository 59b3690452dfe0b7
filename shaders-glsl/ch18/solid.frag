#version 450
// 18.5's solid textures with the book's constants, by the shaders' turbulence
//   turbulence(t) = 2|N(t) - 0.5| + |N(2t) - 0.5| + 0.5|N(4t) - 0.5|   (per component)
// over the periodic noise volume N: sampled from the volume a compute pass generated
// (SOURCE 0, trilinear) or computed here from the same tables (SOURCE 1, exact).
// pp = the object position * frequency.
// MATERIAL 0 marble (18.5): f = 0.5(1 + sin(pp.x + scale ns.x)), ns = turbulence(0.1 pp),
//   colour mix(c1, c2, f^3), spec (n.h)^70 (1 - f) (0.7, 0.7, 0).
// MATERIAL 1 wood (18.6): f = 0.5(1 + sin(12 sqrt(pp.x^2 + pp.z^2) + scale ns.x)), colour
//   mix(c1, c2, f^2), spec as marble.
// MATERIAL 2 erosion: factor = the sum of ns's four components; discard below threshold;
//   f = smoothstep(threshold, threshold + 0.3, factor) (the book's undefined `offs` read as the
//   threshold); f (diff (0.5, 0, 0) + (n.h)^30 (0.7, 0.7, 0)).
// diff = max(n.l, 0) + 0.3 throughout (the book's marble writes a vec4 constructor there by
// mistake).
layout(constant_id = 0) const int MATERIAL = 0;
layout(constant_id = 1) const int SOURCE = 0;

layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: the light in eye space
    vec4 params;     // x: frequency, y: scale, z: threshold, w: the volume's period
} material;
layout(set = 0, binding = 1) uniform sampler3D noiseVolume;

// Bindings 0 and 1 are the mesh pass's material and texture.
#define NOISE_TABLES_BINDING 3
#define CELL_POINTS_BINDING 4
#include "ch18/tables.glsl"
#include "noise.glsl"

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 3) in vec3 vObject;
layout(location = 0) out vec4 color;

#define NOISE_PERIOD int(material.params.w)
#include "ch18/noise-volume.glsl"

void main() {
    vec3 n = normalize(vNormalEye);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 v = normalize(-vPosEye);
    vec3 h = normalize(l + v);
    vec3 pp = vObject * material.params.x;
    vec4 ns = turbulence(0.1 * pp);
    float scale = material.params.y;
    float diff = max(dot(n, l), 0.0) + 0.3;
    vec3 specColor = vec3(0.7, 0.7, 0.0);
    if (MATERIAL == 2) {
        float factor = ns.x + ns.y + ns.z + ns.w;
        float threshold = material.params.z;
        if (factor < threshold) {
            discard;
        }
        float f = smoothstep(threshold, threshold + 0.3, factor);
        float spec = pow(max(dot(n, h), 0.0), 30.0);
        color = vec4(f * (diff * vec3(0.5, 0.0, 0.0) + spec * specColor), 1.0);
        return;
    }
    float f;
    vec3 c;
    if (MATERIAL == 0) {
        f = 0.5 * (1.0 + sin(pp.x + scale * ns.x));
        c = mix(vec3(0.7, 0.7, 0.7), vec3(0.0, 0.1, 1.0), f * f * f);
    } else {
        f = 0.5 * (1.0 + sin(12.0 * sqrt(pp.x * pp.x + pp.z * pp.z) + scale * ns.x));
        c = mix(vec3(0.7, 0.6, 0.1), vec3(0.21, 0.19, 0.0), f * f);
    }
    float spec = pow(max(dot(n, h), 0.0), 70.0) * (1.0 - f);
    color = vec4(diff * c + spec * specColor, 1.0);
}
