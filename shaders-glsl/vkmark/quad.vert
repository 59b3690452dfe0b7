#version 450
// vkmark's 2D scenes: a quad of clip-space positions, placed by (centre, half size).
layout(push_constant) uniform Quad {
    vec4 place; // xy centre, zw half size, in clip space
    vec2 step;  // one pixel of the window in texture coordinates (effect2d)
} quad;

layout(location = 0) in vec2 position;
layout(location = 1) in vec2 texcoord;
layout(location = 0) out vec2 vTex;

void main() {
    vTex = texcoord;
    gl_Position = vec4(quad.place.xy + quad.place.zw * position, 0.0, 1.0);
}
