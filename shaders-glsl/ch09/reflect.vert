#version 450
// 9.10 environment mapping: world-space position and normal (the normal by the inverse
// transpose of the model matrix's upper 3x3, the book's nm).
layout(push_constant) uniform Transform {
    mat4 mvp;
    mat4 model;
} transform;

layout(location = 0) in vec3 position;
layout(location = 2) in vec3 normal;
layout(location = 0) out vec3 vPosWorld;
layout(location = 1) out vec3 vNormalWorld;

void main() {
    vPosWorld = (transform.model * vec4(position, 1.0)).xyz;
    vNormalWorld = transpose(inverse(mat3(transform.model))) * normal;
    gl_Position = transform.mvp * vec4(position, 1.0);
}
