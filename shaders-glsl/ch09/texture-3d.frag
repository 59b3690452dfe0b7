#version 450
// 9.10: a 3D texture indexed by the object-space position (scaled; REPEAT tiles the volume),
// so the pattern is carved through the solid and stays fixed to it as it turns. `lit` > 0
// adds a head-light diffuse term for shape.
layout(set = 0, binding = 0) uniform Material {
    vec4 params; // x: texture coordinates per object unit, y: lit (0 or 1)
} material;
layout(set = 0, binding = 1) uniform sampler3D volume;

layout(location = 0) in vec3 vPosEye;
layout(location = 2) in vec3 vNormalEye;
layout(location = 3) in vec3 vPosObject;
layout(location = 0) out vec4 color;

void main() {
    vec3 c = texture(volume, vPosObject * material.params.x).rgb;
    if (material.params.y > 0.0) {
        float d = abs(dot(normalize(vNormalEye), normalize(-vPosEye)));
        c *= 0.35 + 0.65 * d;
    }
    color = vec4(c, 1.0);
}
