#version 450
// A branch chosen by a uniform-buffer value (VIA_SPEC == 0) or by a specialization constant
// (VIA_SPEC == 1): the reproducer of tests/tests/driver_inline_uniforms.rs. Each case does
// enough work (kept by its tiny weight) for a driver that inlines the uniform (lavapipe) to
// find recompiling worth it.
layout(constant_id = 0) const int VIA_SPEC = 0;
layout(constant_id = 1) const int SPEC_CHOICE = 0;

layout(set = 0, binding = 0) uniform Choice {
    ivec4 choice;   // x: the case
    vec4 k;         // a value every case uses
} u;

layout(location = 0) out vec4 o_color;

vec3 work(vec3 p, float a, float b) {
    for (int i = 0; i < 8; ++i) {
        p = sin(p * a + b) * cos(p.yzx * b - a) + p.zxy * 0.5;
    }
    return p;
}

void main() {
    int choice = VIA_SPEC != 0 ? SPEC_CHOICE : u.choice.x;
    vec3 p = vec3(gl_FragCoord.xy / 16.0, u.k.x);
    vec3 c;
    switch (choice) {
    case 0:
        c = vec3(1.0, 0.0, 0.0) + 1e-6 * work(p, 1.1, 0.3);
        break;
    case 1:
        c = vec3(0.0, 1.0, 0.0) + 1e-6 * work(p, 2.3, 0.7);
        break;
    case 2:
        c = vec3(0.0, 0.0, 1.0) + 1e-6 * work(p, 3.7, 1.9);
        break;
    case 3:
        c = vec3(1.0, 1.0, 0.0) + 1e-6 * work(p, 0.4, 2.2);
        break;
    case 4:
        c = vec3(0.0, 1.0, 1.0) + 1e-6 * work(p, 5.1, 0.1);
        break;
    default:
        c = vec3(1.0, 0.0, 1.0) + 1e-6 * work(p, 1.7, 1.3);
        break;
    }
    o_color = vec4(c, 1.0);
}
