#version 450
// Fig. 1.2: textured and lit torus. Blinn-Phong in eye space:
// I = albedo * (ka + kd * max(n.l, 0)) + ks * max(n.h, 0)^p, h = normalize(l + v).
layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: light position in eye space
    vec4 coeffs;     // ka, kd, ks, p
    vec4 repeat;     // texture repeat (u, v)
} material;
layout(set = 0, binding = 1) uniform sampler2D albedoMap;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 v = normalize(-vPosEye);   // the eye is at the origin of eye space
    vec3 h = normalize(l + v);
    vec3 albedo = texture(albedoMap, vTex * material.repeat.xy).rgb;
    float diffuse = max(dot(n, l), 0.0);
    float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), material.coeffs.w) : 0.0;
    color = vec4(albedo * (material.coeffs.x + material.coeffs.y * diffuse) + material.coeffs.z * specular, 1.0);
}
