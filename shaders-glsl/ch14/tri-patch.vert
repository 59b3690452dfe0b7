#version 450
// 14.6, PN triangles and Phong tessellation: the vertex stage forwards each corner's
// object-space position and unit normal; the tessellation stages curve the triangle.
layout(location = 0) in vec3 position;
layout(location = 2) in vec3 normal;
layout(location = 0) out vec3 vPos;
layout(location = 1) out vec3 vNormal;

void main() {
    vPos = position;
    vNormal = normalize(normal);
    gl_Position = vec4(position, 1.0);
}
