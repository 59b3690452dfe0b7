#version 450
// 14.2's pass-through geometry shader: triangles in, a 3-vertex triangle_strip out, every
// vertex re-emitted with the vertex stage's outputs (common/mesh.vert) unchanged.
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

layout(location = 0) in vec3 vPosEye[];
layout(location = 1) in vec2 vTex[];
layout(location = 2) in vec3 vNormalEye[];
layout(location = 0) out vec3 gPosEye;
layout(location = 1) out vec2 gTex;
layout(location = 2) out vec3 gNormalEye;

void main() {
    for (int i = 0; i < 3; i++) {
        gl_Position = gl_in[i].gl_Position;
        gPosEye = vPosEye[i];
        gTex = vTex[i];
        gNormalEye = vNormalEye[i];
        EmitVertex();
    }
    EndPrimitive();
}
