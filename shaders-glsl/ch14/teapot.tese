#version 450
// 14.6: the teapot's evaluation shader: each generated (u, v) on its bicubic patch (P_ij at
// i + 4j), the normal from the partial derivatives, p_u x p_v (outward: the patches are
// transposed on load), taken slightly inside the domain where it vanishes (the lid's and the
// bottom's collapsed edges), as the CPU tessellation does. Outputs are those of
// common/mesh.vert, so common/lit.frag shades it as it shades the CPU mesh. Winding cw: the
// triangles then turn as the CPU mesh's do (front faces outside, under the y-flipping projection).
layout(quads, equal_spacing, cw) in;
#include "transform.glsl"
#include "teapot-eval.glsl"

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;

void main() {
    vec2 uv = gl_TessCoord.xy;
    vec3 p;
    vec3 n;
    patchPoint(uv, p, n);
    vec4 e = transform.mv * vec4(p, 1.0);
    vPosEye = e.xyz;
    vTex = uv;
    vNormalEye = transpose(inverse(mat3(transform.mv))) * n;
    gl_Position = transform.mvp * vec4(p, 1.0);
}
