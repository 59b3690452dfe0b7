#version 450
// 18.5 procedural water's surface: deep water colour, the sky reflected by a Schlick Fresnel
// term (F0 = 0.02), and the sun's highlight.
layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;
    vec4 params;
    vec4 drift;
} material;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    vec3 v = normalize(-vPosEye);
    if (dot(n, v) < 0.0) {
        n = -n;
    }
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 h = normalize(l + v);
    float fresnel = 0.02 + 0.98 * pow(1.0 - max(dot(n, v), 0.0), 5.0);
    vec3 deep = vec3(0.02, 0.12, 0.20);
    vec3 sky = vec3(0.60, 0.75, 0.90);
    float spec = pow(max(dot(n, h), 0.0), 120.0);
    color = vec4(mix(deep, sky, fresnel) + 0.8 * spec * vec3(1.0, 0.95, 0.85), 1.0);
}
