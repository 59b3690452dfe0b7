// 14.6's bicubic Bezier evaluation: U = (1, u, u^2, u^3); the matrix with columns
// (1,0,0,0), (-3,3,0,0), (3,-6,3,0), (-1,3,-3,1) turns U into the four cubic Bernstein
// values; p = sum_i sum_j Bu_i Bv_j P_ij, control point P_ij at index i + 4j.
#include "tess.glsl"

vec3 bezierPatch(vec2 uv) {
    const mat4 B = mat4(1.0, 0.0, 0.0, 0.0,
                        -3.0, 3.0, 0.0, 0.0,
                        3.0, -6.0, 3.0, 0.0,
                        -1.0, 3.0, -3.0, 1.0);
    float u = uv.x;
    float v = uv.y;
    vec4 bu = B * vec4(1.0, u, u * u, u * u * u);
    vec4 bv = B * vec4(1.0, v, v * v, v * v * v);
    vec3 p = vec3(0.0);
    for (int j = 0; j < 4; j++) {
        for (int i = 0; i < 4; i++) {
            p += bu[i] * bv[j] * gl_in[i + 4 * j].gl_Position.xyz;
        }
    }
    return p;
}
