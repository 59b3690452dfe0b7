// 14.6, Phong tessellation: P' = u P0 + v P1 + w P2 (gl_TessCoord = (u, v, w)), projected
// onto each corner's tangent plane, pi_i = P' - (P' - P_i, n_i) n_i, and blended:
// P* = (1 - ALPHA) P' + ALPHA (u pi_0 + v pi_1 + w pi_2) (the book's listing is ALPHA = 1);
// normal = normalize(u n0 + v n1 + w n2).
layout(constant_id = 2) const float ALPHA = 1.0;

layout(location = 0) in vec3 tPos[];
layout(location = 1) in vec3 tNormal[];

void evaluate(vec3 c, out vec3 p, out vec3 n) {
    vec3 linear = c.x * tPos[0] + c.y * tPos[1] + c.z * tPos[2];
    vec3 curved = vec3(0.0);
    for (int i = 0; i < 3; i++) {
        curved += c[i] * (linear - dot(linear - tPos[i], tNormal[i]) * tNormal[i]);
    }
    p = mix(linear, curved, ALPHA);
    n = normalize(c.x * tNormal[0] + c.y * tNormal[1] + c.z * tNormal[2]);
}
