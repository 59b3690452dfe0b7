#version 450
// Sec. 16.11: the bloom's bright pass at half resolution: one bilinear tap at the shared
// corner of each 2x2 block of the HDR scene (their box average), black where its luminance
// (0.27, 0.67, 0.06) is below the threshold, the colour itself above.
#include "ch16/tonemap.glsl"

layout(set = 0, binding = 0) uniform sampler2D hdrScene;

layout(push_constant) uniform Push {
    vec4 params; // x threshold
} pc;

layout(location = 0) out vec4 color;

void main() {
    vec2 uv = (2.0 * gl_FragCoord.xy) / vec2(textureSize(hdrScene, 0));
    vec3 c = textureLod(hdrScene, uv, 0.0).rgb;
    color = vec4(hdr_luminance(c) < pc.params.x ? vec3(0.0) : c, 1.0);
}
