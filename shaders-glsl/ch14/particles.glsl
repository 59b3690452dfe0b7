// Push constants of 14.3's particle techniques.
layout(push_constant) uniform Particles {
    mat4 mvp;
    vec4 box;        // boxSize in xyz
    float dt;
    int cornerFix;
    uint count;
    uint pad;
} particles;
