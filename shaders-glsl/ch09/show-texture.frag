#version 450
// Shows a whole render target over the output, nearest texel (texelFetch): at an output of the
// target's size, texel for texel.
layout(set = 0, binding = 0) uniform sampler2D target;
layout(push_constant) uniform Output {
    vec2 size;
} outputSize;
layout(location = 0) out vec4 color;

void main() {
    ivec2 t = textureSize(target, 0);
    ivec2 p = ivec2(floor(gl_FragCoord.xy * vec2(t) / outputSize.size));
    color = vec4(texelFetch(target, clamp(p, ivec2(0), t - 1), 0).rgb, 1.0);
}
