#version 450
// Shows a filter chain's RGBA32F result texel for texel in the technique's output. The filters
// work on stored values (an 8-bit file's bytes / 255, like the book's GL textures), so for an
// sRGB output the value is decoded first and the attachment's encode stores it back unchanged.
#include "color.glsl"

layout(set = 0, binding = 0) uniform sampler2D src;
layout(push_constant) uniform Present { int srgb; } p;
layout(location = 0) out vec4 color;

void main() {
    vec4 c = texelFetch(src, ivec2(gl_FragCoord.xy), 0);
    if (p.srgb == 1) {
        c.rgb = srgb_decode(c.rgb);
    }
    color = c;
}
