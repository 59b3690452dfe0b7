#version 450
// vkmark's per-fragment shadings, chosen by a specialization constant:
// 1 blinn-phong-inf (light and viewer at infinity), 2 phong (point light), 3 cel (toon).
#include "vkmark/model.glsl"

layout(constant_id = 0) const int SHADING = 1;

layout(location = 0) in vec3 vNormal;
layout(location = 1) in vec4 vPos;
layout(location = 0) out vec4 outColor;

const vec4 LIGHT_DIFFUSE = vec4(0.8, 0.8, 0.8, 1.0);
const vec4 LIGHT_SPECULAR = vec4(0.8, 0.8, 0.8, 1.0);
const float SHININESS = 250.0;

vec4 blinn_phong_inf() {
    vec3 n = normalize(vNormal);
    vec3 l = normalize(vec3(20.0, -20.0, 10.0));
    vec3 h = normalize(vec3(0.40824, -0.40824, 0.81649));
    vec4 diffuse = material.diffuse * LIGHT_DIFFUSE * max(dot(n, l), 0.0);
    vec4 ambient = vec4(0.011, 0.011, 0.011, 1.0);
    vec4 specular = LIGHT_SPECULAR * pow(max(dot(n, h), 0.0), SHININESS);
    return vec4((ambient + specular + diffuse).xyz, 1.0);
}

vec4 phong() {
    vec4 light = vec4(20.0, -20.0, 10.0, 1.0);
    vec3 e = normalize(-vPos.xyz);
    vec3 l = normalize(light.xyz / light.w - vPos.xyz / vPos.w);
    vec3 n = normalize(vNormal);
    vec3 r = reflect(-l, n);
    float spec = pow(max(0.0, dot(r, e)), SHININESS);
    float diff = max(0.0, dot(n, l));
    return LIGHT_SPECULAR * spec + vec4(0.0022, 0.0022, 0.0022, 1.0)
        + LIGHT_DIFFUSE * material.diffuse * diff;
}

vec4 cel() {
    vec3 light = vec3(4.0, -3.0, 1.0);
    vec4 color = vec4(0.0, 0.08, 0.0, 1.0);
    vec3 vl = light - vPos.xyz;
    vec3 n = normalize(vNormal);
    vec3 l = normalize(vl);
    float ndotl = dot(n, l);
    float m = max(ndotl, 0.0);
    float att = length(vec4(light, 1.0)) / length(vl);
    if (att * m >= 0.1) {
        color = vec4(0.0, 0.35, 0.0, 1.0);
    }
    vec3 v = normalize(-vPos.xyz);
    // The outline: surfaces seen edge-on.
    if (dot(v, n) < mix(0.1, 0.4, m)) {
        color = vec4(0.0, 0.0, 0.0, 1.0);
    }
    vec3 r = reflect(-l, n);
    float si = pow(max(0.0, dot(r, v)), 10.0);
    if (ndotl > 0.0 && att * si > 0.5) {
        color = 0.7 * vec4(0.8, 0.8, 0.8, 0.7) + 0.3 * color;
    }
    return vec4(color.xyz, 1.0);
}

void main() {
    if (SHADING == 1) {
        outColor = blinn_phong_inf();
    } else if (SHADING == 2) {
        outColor = phong();
    } else {
        outColor = cel();
    }
}
