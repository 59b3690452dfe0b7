#version 450
// 9.10 environment mapping: the cube map at the reflected view direction. ERRATUM (book's
// shader): it forms v = eye - p with p in eye space but eye in world space, and passes that
// to-eye vector to reflect(), which takes the incident direction. Here both are world-space and
// the incident direction is p - eye, so the environment stays fixed to the world.
layout(set = 0, binding = 0) uniform Eye {
    vec4 eye;
} view;
layout(set = 0, binding = 1) uniform samplerCube environment;
layout(location = 0) in vec3 vPosWorld;
layout(location = 1) in vec3 vNormalWorld;
layout(location = 0) out vec4 color;

void main() {
    vec3 i = normalize(vPosWorld - view.eye.xyz);
    vec3 r = reflect(i, normalize(vNormalWorld));
    color = vec4(texture(environment, r).rgb, 1.0);
}
