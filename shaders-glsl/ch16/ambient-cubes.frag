#version 450
// Ambient cubes (16.15), the lookup: the G-buffer lit by the directional light (PCF shadow)
// plus albedo * the ambient cube at the point: each cube's six colours blended by the squared
// normal components (13.16, renderer::lighting::env::AmbientCube::eval), from the nearest cube
// of the grid (LOOKUP 0) or trilinearly from the 8 around the point (LOOKUP 1). SHOW: 0 the
// image, 1 the ambient cube's colour (without albedo), 2 the direct light.
#include "gbuffer-kit.glsl"
#include "shadow.glsl"

layout(constant_id = 0) const int SHOW = 0;
layout(constant_id = 1) const int LOOKUP = 1;
layout(set = 0, binding = 0) uniform sampler2D normalDepth;
layout(set = 0, binding = 1) uniform sampler2D albedo;
layout(set = 0, binding = 2) uniform sampler2D shadowMap;
layout(std430, set = 0, binding = 3) readonly buffer Faces {
    vec4 faces[];
};
layout(set = 0, binding = 4) uniform View {
    mat4 invView;
    mat4 lightViewProj;
    vec4 frustum;   // tanHalf.xy, image size
    vec4 toLight;   // xyz unit, w irradiance E
    vec4 gridLo;    // xyz the first cube's centre, w strength
    vec4 gridStep;  // xyz spacing, w cubes per axis
    vec4 shadow;    // bias, PCF radius, normal offset
} view;

layout(location = 0) out vec4 outColor;

const vec3 BACKGROUND = vec3(0.55, 0.6, 0.68);

vec3 cubeColour(ivec3 c, vec3 n) {
    int g = int(view.gridStep.w);
    int i = ((c.z * g) + c.y) * g + c.x;
    vec3 sq = n * n;
    return sq.x * faces[i * 6 + (n.x >= 0.0 ? 0 : 1)].rgb
         + sq.y * faces[i * 6 + (n.y >= 0.0 ? 2 : 3)].rgb
         + sq.z * faces[i * 6 + (n.z >= 0.0 ? 4 : 5)].rgb;
}

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 g = texelFetch(normalDepth, px, 0);
    if (g.w >= 0.0) {
        // Not `SHOW == 1 ? vec3(0.0) : BACKGROUND`: with a specialization constant and two
        // constants glslang folds that into a spec-constant OpSelect of a scalar condition on
        // vectors, which Mesa applies to the first component only.
        outColor = vec4(BACKGROUND, 1.0);
        if (SHOW == 1) {
            outColor = vec4(0.0, 0.0, 0.0, 1.0);
        }
        return;
    }
    vec3 e = eyeFromZ(vec2(px) + 0.5, view.frustum.zw, g.w, view.frustum.xy);
    vec3 p = (view.invView * vec4(e, 1.0)).xyz;
    vec3 n = normalize(mat3(view.invView) * g.xyz);
    int cells = int(view.gridStep.w);
    vec3 t = clamp((p - view.gridLo.xyz) / view.gridStep.xyz, vec3(0.0), vec3(float(cells - 1)));
    vec3 ambient;
    if (LOOKUP == 0) {
        ambient = cubeColour(ivec3(floor(t + 0.5)), n);
    } else {
        ivec3 i0 = min(ivec3(floor(t)), ivec3(cells - 2));
        vec3 f = t - vec3(i0);
        ambient = vec3(0.0);
        for (int k = 0; k < 8; k++) {
            ivec3 o = ivec3(k & 1, (k >> 1) & 1, k >> 2);
            vec3 w3 = mix(vec3(1.0) - f, f, vec3(o));
            ambient += w3.x * w3.y * w3.z * cubeColour(i0 + o, n);
        }
    }
    ambient *= view.gridLo.w;
    vec3 a = texelFetch(albedo, px, 0).rgb;
    float lit = shadowPcf(shadowMap, view.lightViewProj, p + n * view.shadow.z, view.shadow.x,
                          int(view.shadow.y));
    vec3 direct = a * view.toLight.w * max(dot(n, view.toLight.xyz), 0.0) * lit;
    vec3 c = direct + a * ambient;
    if (SHOW == 1) {
        c = ambient;
    } else if (SHOW == 2) {
        c = direct;
    }
    outColor = vec4(c, 1.0);
}
