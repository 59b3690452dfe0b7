#version 450
// Sec. 16.5: world-space position and tangent frame of the environment-mapped object (the
// model is a rotation: its upper 3x3 is its own normal matrix).
layout(push_constant) uniform Transform {
    mat4 mvp;
    mat4 model;
} transform;

layout(location = 0) in vec3 pos;
layout(location = 1) in vec2 texCoord;
layout(location = 2) in vec3 normal;
layout(location = 3) in vec3 tangent;
layout(location = 4) in vec3 binormal;

layout(location = 0) out vec3 p;
layout(location = 1) out vec3 n;
layout(location = 2) out vec3 t;
layout(location = 3) out vec3 b;
layout(location = 4) out vec2 tex;

void main() {
    mat3 m = mat3(transform.model);
    p = (transform.model * vec4(pos, 1.0)).xyz;
    n = m * normal;
    t = m * tangent;
    b = m * binormal;
    tex = texCoord;
    gl_Position = transform.mvp * vec4(pos, 1.0);
}
