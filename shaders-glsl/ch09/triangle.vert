#version 450
// 9.4: the triangle is given directly in normalized device coordinates.
layout(location = 0) in vec3 position;

void main() {
    // The book's coordinates are OpenGL's (y up); Vulkan's NDC has y down, so y is negated
    // to keep the apex at the top of the image.
    gl_Position = vec4(position.x, -position.y, position.z, 1.0);
}
