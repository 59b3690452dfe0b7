#version 450
// 18.3 L-system tubes: Blinn-Phong, the colour from bark to leaf by the branch depth the
// turtle drew the segment at (carried in the texture coordinate's u).
layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: the light in eye space
    vec4 bark;       // rgb
    vec4 leaf;       // rgb
} material;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 v = normalize(-vPosEye);
    vec3 h = normalize(l + v);
    vec3 base = mix(material.bark.rgb, material.leaf.rgb, clamp(vTex.x, 0.0, 1.0));
    float diff = max(dot(n, l), 0.0);
    float spec = diff > 0.0 ? pow(max(dot(n, h), 0.0), 20.0) : 0.0;
    color = vec4(base * (0.3 + 0.7 * diff) + 0.15 * spec, 1.0);
}
