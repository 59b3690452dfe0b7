#version 450
// Ambient cubes (16.15), the update's render: the corner scene seen from a cube's centre,
// one cube-map face per pass (common/gbuffer.vert with mv = the model: world space), lit by the
// directional light with the kit's PCF shadow and a sky ambient, as the radiance the cube
// projects (in the image's units: albedo * E cos, as the composite's direct light).
#include "shadow.glsl"

layout(set = 0, binding = 0) uniform Materials {
    vec4 albedo[8];
    vec4 second[8];
} materials;
layout(set = 0, binding = 1) uniform sampler2D shadowMap;
layout(set = 0, binding = 2) uniform Light {
    mat4 lightViewProj;
    vec4 toLight;  // xyz unit, w irradiance E
    vec4 sky;      // rgb sky ambient, w unused
    vec4 shadow;   // bias, PCF radius, normal offset, unused
} light;

layout(location = 0) in vec3 vPosEye;     // world, here
layout(location = 1) in vec3 vNormalEye;  // world, here
layout(location = 2) in vec3 vObject;
layout(location = 3) flat in uint vMaterial;

layout(location = 0) out vec4 outRadiance;

void main() {
    uint m = min(vMaterial, 7u);
    vec3 c = materials.albedo[m].rgb;
    vec4 b = materials.second[m];
    if (b.w > 0.0) {
        ivec2 cell = ivec2(floor(vObject.xz / b.w));
        if (((cell.x + cell.y) & 1) != 0) {
            c = b.rgb;
        }
    }
    vec3 n = normalize(vNormalEye);
    float lit = shadowPcf(shadowMap, light.lightViewProj, vPosEye + n * light.shadow.z,
                          light.shadow.x, int(light.shadow.y));
    float nl = max(dot(n, light.toLight.xyz), 0.0);
    outRadiance = vec4(c * (light.toLight.w * nl * lit + light.sky.rgb), 1.0);
}
