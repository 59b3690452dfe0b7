#version 450
// The composite pass of the transparency trick (16.13): the lit image holds the transparent
// surface on odd rows and the opaque surface behind it on even rows, each with its G-buffer
// alpha in .a (1 on opaque pixels). Each pixel c is blended with its neighbour c2 one row up the
// screen, which has the other parity. The book reads offset (0, 1) in OpenGL's y-up window
// coordinates, i.e. the pixel above; Vulkan's framebuffer y grows downwards, so the pixel above
// is (0, -1) here. Row 0 has none and pairs with itself (the book's clamp to edge).
layout(set = 0, binding = 0) uniform sampler2D lit;

// blend 1: the book's composite; 0: the lit image unchanged, alpha included (debug:
// transparency=interlaced).
layout(push_constant) uniform Push {
    uint blend;
} pc;

layout(location = 0) out vec4 outColor;

// An alpha below 1 - EPS is transparent (the G-buffer may round alpha, never 1).
const float EPS = 1.0 / 1024.0;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 c = texelFetch(lit, p, 0);
    if (pc.blend == 0u) {
        outColor = c;
        return;
    }
    vec4 c2 = texelFetch(lit, ivec2(p.x, max(p.y - 1, 0)), 0);
    float a = c.a;
    float a2 = c2.a;
    vec3 color;
    if (a2 < 1.0 - EPS) {
        // c2 is the transparent surface over the opaque c: a2 * c2 + (1 - a2) * c.
        color = mix(c.rgb, c2.rgb, a2);
    } else if (a < 1.0 - EPS) {
        // c is the transparent surface over the opaque c2: a * c + (1 - a) * c2.
        color = mix(c2.rgb, c.rgb, a);
    } else {
        // ERRATUM: the book's listing ends without this branch (and drops the parenthesis of
        // its second `if`), leaving every pixel without transparency unset; it keeps c.
        color = c.rgb;
    }
    outColor = vec4(color, 1.0);
}
