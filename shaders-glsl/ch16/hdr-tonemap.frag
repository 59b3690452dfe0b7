#version 450
// Sec. 16.11: the HDR scene plus the blurred bright pass (weight bloom), times the exposure
// (key / adapted luminance from the reduction, or a fixed one), through a tone-mapping
// operator (OP, constant_id 0: 0 x/(x+1), 1 1-exp(-kx), 2 (16.25) filmic, 3 ACES fit). The
// filmic curve has the display gamma built in: it is decoded back to linear, which the sRGB
// output encodes again. SHOW (constant_id 1): 0 tone-mapped, 1 the HDR scene as is, 2 the bloom.
#include "ch16/tonemap.glsl"
#include "color.glsl"

layout(constant_id = 0) const int OP = 2;
layout(constant_id = 1) const int SHOW = 0;

layout(set = 0, binding = 0) uniform sampler2D hdrScene;
layout(set = 0, binding = 1) uniform sampler2D bloom;
layout(set = 0, binding = 2) readonly buffer State { vec4 state; };

layout(push_constant) uniform Push {
    vec4 params; // x bloom weight, y k of OP 1, z fixed exposure (0: the adapted one)
    vec4 extent; // xy output size
} pc;

layout(location = 0) out vec4 color;

void main() {
    vec3 c = texelFetch(hdrScene, ivec2(gl_FragCoord.xy), 0).rgb;
    vec3 b = textureLod(bloom, gl_FragCoord.xy / pc.extent.xy, 0.0).rgb;
    if (SHOW == 1) {
        color = vec4(c, 1.0);
        return;
    }
    if (SHOW == 2) {
        color = vec4(b, 1.0);
        return;
    }
    float exposure = pc.params.z > 0.0 ? pc.params.z : state.z;
    vec3 x = exposure * (c + pc.params.x * b);
    vec3 y = vec3(hdr_tonemap(OP, x.r, pc.params.y), hdr_tonemap(OP, x.g, pc.params.y),
                  hdr_tonemap(OP, x.b, pc.params.y));
    if (OP == 2) {
        y = srgb_decode(clamp(y, 0.0, 1.0));
    }
    color = vec4(y, 1.0);
}
