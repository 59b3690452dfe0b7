// 14.6, curved PN triangles: p = (b300 u + 3 b210 v + 3 b201 w) u^2 + (b030 v + 3 b120 u +
// 3 b021 w) v^2 + (b003 w + 3 b012 v + 3 b102 u) w^2 + 6 b111 u v w; n = n200 u^2 + n020 v^2 +
// n002 w^2 + 2 n110 u v + 2 n011 v w + 2 n101 u w, normalized (the Bernstein form).
layout(location = 0) in vec3 tPos[];
layout(location = 1) in vec3 tNormal[];
layout(location = 2) patch in vec3 b210;
layout(location = 3) patch in vec3 b120;
layout(location = 4) patch in vec3 b021;
layout(location = 5) patch in vec3 b012;
layout(location = 6) patch in vec3 b102;
layout(location = 7) patch in vec3 b201;
layout(location = 8) patch in vec3 b111;
layout(location = 9) patch in vec3 n110;
layout(location = 10) patch in vec3 n011;
layout(location = 11) patch in vec3 n101;

void evaluate(vec3 c, out vec3 p, out vec3 n) {
    float u = c.x;
    float v = c.y;
    float w = c.z;
    p = (tPos[0] * u + 3.0 * b210 * v + 3.0 * b201 * w) * u * u
      + (tPos[1] * v + 3.0 * b120 * u + 3.0 * b021 * w) * v * v
      + (tPos[2] * w + 3.0 * b012 * v + 3.0 * b102 * u) * w * w
      + 6.0 * b111 * u * v * w;
    n = normalize(tNormal[0] * u * u + tNormal[1] * v * v + tNormal[2] * w * w
      + 2.0 * n110 * u * v + 2.0 * n011 * v * w + 2.0 * n101 * u * w);
}
