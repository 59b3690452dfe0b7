#version 450
// Shows a filter chain's RGBA32F result texel for texel in the technique's output. The filters
// work on stored values (an 8-bit file's bytes / 255, like the book's GL textures), so for an
// sRGB output the value is decoded first and the attachment's encode stores it back unchanged.
layout(set = 0, binding = 0) uniform sampler2D src;
layout(push_constant) uniform Present { int srgb; } p;
layout(location = 0) out vec4 color;

void main() {
    vec4 c = texelFetch(src, ivec2(gl_FragCoord.xy), 0);
    if (p.srgb == 1) {
        vec3 v = clamp(c.rgb, 0.0, 1.0);
        vec3 lo = v / 12.92;
        vec3 hi = pow((v + 0.055) / 1.055, vec3(2.4));
        c.rgb = mix(hi, lo, lessThanEqual(v, vec3(0.04045)));
    }
    color = c;
}
