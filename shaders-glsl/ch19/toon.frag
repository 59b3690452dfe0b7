#version 450
// 19.1 cartoon shading: diffuse and specular quantised to the book's steps, by branches
// (QUANTISE 0) or by looking the diffuse up in a 1D ramp texture built from the same steps
// (QUANTISE 1, nearest filtering: the book's alternative).
#include "npr.glsl"

layout(constant_id = 0) const int QUANTISE = 0;

layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: the light in eye space
    vec4 diffColor;  // the book's yellow
    vec4 specColor;  // white; w: the exponent 50
} material;
layout(set = 0, binding = 1) uniform sampler2D ramp;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 v = normalize(-vPosEye);
    vec3 h = normalize(l + v);
    float nl = max(dot(n, l), 0.0);
    float diff;
    if (QUANTISE == 0) {
        diff = toonDiffuse(nl);
    } else {
        diff = texture(ramp, vec2(nl, 0.5)).r;
    }
    float spec = toonSpecular(pow(max(dot(n, h), 0.0), material.specColor.w));
    color = vec4(diff * material.diffColor.rgb + spec * material.specColor.rgb, 1.0);
}
