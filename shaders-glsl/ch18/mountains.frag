#version 450
// 18.2 fractal mountains coloured by height: water below the sea level, then grass, rock and
// snow by the height's fraction of the terrain's range (smoothly blended bands), lit by
// Blinn-Phong (snow and water shine). The object position's z is the height.
layout(set = 0, binding = 0) uniform Material {
    vec4 lightEye;   // xyz: the light in eye space
    vec4 range;      // x: lowest, y: highest height, z: sea level (fraction), w: unused
} material;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 3) in vec3 vObject;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 l = normalize(material.lightEye.xyz - vPosEye);
    vec3 v = normalize(-vPosEye);
    vec3 h = normalize(l + v);
    float t = (vObject.z - material.range.x) / max(material.range.y - material.range.x, 1e-6);
    float sea = material.range.z;
    vec3 water = vec3(0.10, 0.25, 0.55);
    vec3 grass = vec3(0.25, 0.50, 0.18);
    vec3 rock = vec3(0.45, 0.38, 0.30);
    vec3 snow = vec3(0.95, 0.95, 0.97);
    vec3 c = mix(grass, rock, smoothstep(sea + 0.15, sea + 0.35, t));
    c = mix(c, snow, smoothstep(0.72, 0.80, t));
    float shine = 0.1;
    if (t < sea) {
        c = water;
        shine = 0.5;
    } else if (t > 0.76) {
        shine = 0.3;
    }
    float diff = max(dot(n, l), 0.0);
    float spec = diff > 0.0 ? pow(max(dot(n, h), 0.0), 40.0) : 0.0;
    color = vec4(c * (0.25 + 0.75 * diff) + shine * spec, 1.0);
}
