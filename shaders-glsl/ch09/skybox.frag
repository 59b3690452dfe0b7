#version 450
// The cube map seen from inside: the colour where the ray from the centre along vDir pierces
// the cube (the book's texture(image, p)).
layout(set = 0, binding = 1) uniform samplerCube environment;
layout(location = 0) in vec3 vDir;
layout(location = 0) out vec4 color;

void main() {
    color = vec4(texture(environment, vDir).rgb, 1.0);
}
