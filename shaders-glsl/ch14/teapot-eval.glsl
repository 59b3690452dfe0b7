// 14.6: evaluation of a bicubic patch (P_ij at i + 4j of the 16 control points) and its
// normal p_u x p_v, taken slightly inside the domain where it vanishes (the teapot's collapsed
// lid and bottom edges) as curves::surface does. Shared by teapot.tese and its capturing twin.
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


// Position and unit normal at (u, v).
void patchPoint(vec2 uv, out vec3 p, out vec3 n) {
    evaluate(uv, p, n);
    if (dot(n, n) < 1e-12) {
        // Towards the domain's centre, by 1e-4 of the domain.
        vec2 towards = vec2(uv.x < 0.5 ? 1.0 : -1.0, uv.y < 0.5 ? 1.0 : -1.0);
        vec3 q;
        evaluate(uv + 1e-4 * towards, q, n);
    }
    n = normalize(n);
}
