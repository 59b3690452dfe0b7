#version 450
// 19.4 watercolour: the diffuse and unlit layer thicknesses (19.3)-(19.4) mixed by (19.5)
// with a brush-stroke layer, a noise map stretched along one direction (tex * (6.3, 2.0)).
// SOFT 1 is the book's softer-contour variant (diffuse thickness * max(n.v, 0)).
#include "npr.glsl"

layout(constant_id = 0) const int SOFT = 0;

layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: the light in eye space
    vec4 stretch;    // xy: the noise map's repeat (the book's 6.3, 2.0)
} material;
layout(set = 0, binding = 1) uniform sampler2D noiseMap;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 v = normalize(-vPosEye);
    vec3 h = normalize(l + v);
    float ns = texture(noiseMap, vTex * material.stretch.xy).r;
    color = vec4(watercolor(dot(n, l), dot(n, h), dot(n, v), ns, SOFT == 1), 1.0);
}
