#version 450
// 8.4: one instance of the sphere mesh (radius 0.5) per indirect draw, placed by
// gl_InstanceIndex (the command's firstInstance) from the instance buffer.
layout(push_constant) uniform Transform {
    mat4 viewProj;
    mat4 view;
} transform;
layout(std430, set = 0, binding = 2) readonly buffer Instances {
    vec4 sphere[];
} instances;

layout(location = 0) in vec3 position;
layout(location = 1) in vec2 texcoord;
layout(location = 2) in vec3 normal;
layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;

void main() {
    vec4 s = instances.sphere[gl_InstanceIndex];
    vec3 p = s.xyz + position * (s.w / 0.5);
    vPosEye = (transform.view * vec4(p, 1.0)).xyz;
    vTex = texcoord;
    vNormalEye = mat3(transform.view) * normal;
    gl_Position = transform.viewProj * vec4(p, 1.0);
}
