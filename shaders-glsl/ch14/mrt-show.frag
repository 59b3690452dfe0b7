#version 450
// Shows the two render targets of 14.4 side by side, texel for texel (texelFetch): the lit
// colour on the left half of the output, the encoded normals on the right.
layout(set = 0, binding = 0) uniform sampler2D shadedTarget;
layout(set = 0, binding = 1) uniform sampler2D normalTarget;
layout(location = 0) out vec4 color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    int w = textureSize(shadedTarget, 0).x;
    if (p.x < w) {
        color = texelFetch(shadedTarget, p, 0);
    } else if (p.x < 2 * w) {
        color = texelFetch(normalTarget, ivec2(p.x - w, p.y), 0);
    } else {
        color = vec4(0.0, 0.0, 0.0, 1.0);
    }
}
