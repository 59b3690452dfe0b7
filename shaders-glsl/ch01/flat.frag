#version 450
// Fig. 1.1: the torus in one flat color.
layout(set = 0, binding = 0) uniform Material {
    vec4 color;
} material;

// Interface of common/mesh.vert, declared though unused so the stages match exactly.
layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 color;

void main() {
    color = material.color;
}
