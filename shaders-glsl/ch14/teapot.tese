#version 450
// 14.6: the teapot's evaluation shader: each generated (u, v) on its bicubic patch (P_ij at
// i + 4j), the normal from the partial derivatives, p_u x p_v (outward: the patches are
// transposed on load), taken slightly inside the domain where it vanishes (the lid's and the
// bottom's collapsed edges), as the CPU tessellation does. Outputs are those of
// common/mesh.vert, so common/lit.frag shades it as it shades the CPU mesh. Winding cw: the
// triangles then turn as the CPU mesh's do (front faces outside, under the y-flipping projection).
layout(quads, equal_spacing, cw) in;
#include "transform.glsl"

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;

void bernstein(float t, out vec4 b, out vec4 d) {
    float s = 1.0 - t;
    b = vec4(s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t);
    d = vec4(-3.0 * s * s, 3.0 * s * s - 6.0 * t * s, 6.0 * t * s - 3.0 * t * t, 3.0 * t * t);
}

void evaluate(vec2 uv, out vec3 p, out vec3 n) {
    vec4 bu, du, bv, dv;
    bernstein(uv.x, bu, du);
    bernstein(uv.y, bv, dv);
    p = vec3(0.0);
    vec3 pu = vec3(0.0);
    vec3 pv = vec3(0.0);
    for (int j = 0; j < 4; j++) {
        for (int i = 0; i < 4; i++) {
            vec3 c = gl_in[i + 4 * j].gl_Position.xyz;
            p += bu[i] * bv[j] * c;
            pu += du[i] * bv[j] * c;
            pv += bu[i] * dv[j] * c;
        }
    }
    n = cross(pu, pv);
}

void main() {
    vec2 uv = gl_TessCoord.xy;
    vec3 p;
    vec3 n;
    evaluate(uv, p, n);
    if (dot(n, n) < 1e-12) {
        // Towards the domain's centre, by 1e-4 of the domain, as curves::surface does.
        vec2 towards = vec2(uv.x < 0.5 ? 1.0 : -1.0, uv.y < 0.5 ? 1.0 : -1.0);
        vec3 q;
        evaluate(uv + 1e-4 * towards, q, n);
    }
    vec4 e = transform.mv * vec4(p, 1.0);
    vPosEye = e.xyz;
    vTex = uv;
    vNormalEye = transpose(inverse(mat3(transform.mv))) * normalize(n);
    gl_Position = transform.mvp * vec4(p, 1.0);
}
