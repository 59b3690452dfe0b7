#version 450
// 19.2 extended cartoon shading: a 2D toon map indexed by (0.2 + max(n.l, 0), depth), the
// book's second axis gl_FragCoord.z (the window depth, 0 near to 1 far), so the bands fade
// with distance. AXIS 1 indexes the second axis by the specular highlight instead (one of the
// book's "other possible second axes").
layout(constant_id = 0) const int AXIS = 0;

layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: the light in eye space
    vec4 depthRange; // x, y: the window depths mapped to the map's v = 0 and 1; z: exponent
} material;
layout(set = 0, binding = 1) uniform sampler2D toonMap;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 v = normalize(-vPosEye);
    vec3 h = normalize(l + v);
    float u = 0.2 + max(dot(n, l), 0.0);
    float second;
    if (AXIS == 0) {
        second = clamp((gl_FragCoord.z - material.depthRange.x)
                       / (material.depthRange.y - material.depthRange.x), 0.0, 1.0);
    } else {
        second = pow(max(dot(n, h), 0.0), material.depthRange.z);
    }
    color = vec4(texture(toonMap, vec2(u, second)).rgb, 1.0);
}
