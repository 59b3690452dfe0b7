// 14.2's contour-line rule (Fig. 14.11), shared by the drawing and the capturing geometry
// shaders. f_i = (v_i, n_i) at the triangle's vertices (eye space, v towards the eye); an
// edge (i, j) whose signs (with tolerance EPS) satisfy s_i * s_j <= 0 holds a contour point at
// t = f_j / (f_j - f_i): P = mix(P_j, P_i, t), its fin direction finSize * normalize(mix(n_j,
// n_i, t)). Edges are tried in the book's order 01, 02, 12; the first two points found make
// the fin. Where both ends are within tolerance of zero and equal (f_j == f_i) the book's t is
// 0/0; the midpoint is used instead.
const float EPS = 0.001;

layout(constant_id = 0) const float FIN_SIZE = 0.2;

layout(push_constant) uniform Fins {
    mat4 mv;
    mat4 proj;
} fins;

int signWithTolerance(float v) {
    if (v > EPS) return 1;
    if (v < -EPS) return -1;
    return 0;
}

void addPoint(float f0, int i0, float f1, int i1, vec3 pos[3], vec3 nrm[3],
              inout vec4 points[4], inout vec3 normals[4], inout int count) {
    float t = f1 == f0 ? 0.5 : f1 / (f1 - f0);
    points[count] = vec4(mix(pos[i1], pos[i0], t), 1.0);
    normals[count] = FIN_SIZE * normalize(mix(nrm[i1], nrm[i0], t));
    count++;
}

// The contour points of a triangle (eye-space positions and normals); returns their count
// (0 when the triangle faces the eye or away from it entirely).
int contourPoints(vec3 pos[3], vec3 nrm[3], vec3 view[3], out vec4 points[4], out vec3 normals[4]) {
    float f0 = dot(view[0], nrm[0]);
    float f1 = dot(view[1], nrm[1]);
    float f2 = dot(view[2], nrm[2]);
    int s0 = signWithTolerance(f0);
    int s1 = signWithTolerance(f1);
    int s2 = signWithTolerance(f2);
    int count = 0;
    for (int k = 0; k < 4; k++) {
        points[k] = vec4(0.0);
        normals[k] = vec3(0.0);
    }
    if ((s0 == 1 && s1 == 1 && s2 == 1) || (s0 == -1 && s1 == -1 && s2 == -1)) {
        return 0;
    }
    if (s0 * s1 <= 0) addPoint(f0, 0, f1, 1, pos, nrm, points, normals, count);
    if (s0 * s2 <= 0) addPoint(f0, 0, f2, 2, pos, nrm, points, normals, count);
    if (s1 * s2 <= 0) addPoint(f1, 1, f2, 2, pos, nrm, points, normals, count);
    return count;
}
