#version 450
// The outlines technique's fin method: the surface toon- or Gooch-shaded, the contour fins
// that 14.2's geometry shader extrudes along the silhouette (ch14/fins.geom) in ink.
#include "npr.glsl"

layout(constant_id = 1) const int SHADING = 0;   // 0 toon, 1 Gooch (constant 0 is the fin size)

layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: the light in eye space
    vec4 ink;        // rgb
} material;

layout(location = 0) in vec3 gPosEye;
layout(location = 1) in vec3 gNormalEye;
layout(location = 2) flat in float gFin;
layout(location = 0) out vec4 color;

void main() {
    if (gFin > 0.5) {
        color = vec4(material.ink.rgb, 1.0);
        return;
    }
    vec3 n = normalize(gNormalEye);
    vec3 v = normalize(-gPosEye);
    if (dot(n, v) < 0.0) {
        n = -n;
    }
    vec3 l = normalize(material.lightEye.xyz - gPosEye);
    vec3 h = normalize(l + v);
    vec3 c;
    if (SHADING == 0) {
        c = toonDiffuse(dot(n, l)) * vec3(1.0, 0.9, 0.0) + toonSpecular(pow(max(dot(n, h), 0.0), 50.0)) * vec3(1.0);
    } else {
        c = gooch(dot(n, l), dot(n, h), vec3(0.6), 0.45, 0.45, 70.0, false);
    }
    color = vec4(c, 1.0);
}
