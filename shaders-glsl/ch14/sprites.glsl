// Push constants of the point-sprite geometry shaders of 14.2 (billboards, sun quads):
// mvp = proj * mv; a, b = up and right (billboards) or the sun direction in a (sun quads),
// all in clip space, as the book's shaders use them.
layout(push_constant) uniform Sprites {
    mat4 mvp;
    vec4 a;
    vec4 b;
} sprites;
