#version 450
// The compute version's storage image to the output, texel for texel.
layout(set = 0, binding = 0) uniform sampler2D computed;
layout(location = 0) out vec4 color;

void main() {
    color = texelFetch(computed, ivec2(gl_FragCoord.xy), 0);
}
