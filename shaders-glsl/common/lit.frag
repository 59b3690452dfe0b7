#version 450
// Untextured Blinn-Phong in eye space, lit on both sides (open surfaces such as the
// teapot's patches show their inside): n is flipped on back faces.
// I = base * (ka + kd * max(n.l, 0)) + ks * max(n.h, 0)^p, h = normalize(l + v).
layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: light position in eye space
    vec4 coeffs;     // ka, kd, ks, p
    vec4 front;      // base color of front faces
    vec4 back;       // base color of back faces
} material;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    vec3 base = material.front.rgb;
    if (!gl_FrontFacing) {
        n = -n;
        base = material.back.rgb;
    }
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 v = normalize(-vPosEye);
    vec3 h = normalize(l + v);
    float diffuse = max(dot(n, l), 0.0);
    float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), material.coeffs.w) : 0.0;
    color = vec4(base * (material.coeffs.x + material.coeffs.y * diffuse) + material.coeffs.z * specular, 1.0);
}
