#version 450
// 9.13: each point becomes a 15-pixel square sprite (the book prints glPointSize; in a shader
// it is gl_PointSize, and in Vulkan it must be written whenever points are drawn).
layout(push_constant) uniform Sprite {
    mat4 mvp;
    float size;
} sprite;

layout(location = 0) in vec3 position;

void main() {
    gl_Position = sprite.mvp * vec4(position, 1.0);
    gl_PointSize = sprite.size;
}
