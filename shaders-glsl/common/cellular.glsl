// Worley's cellular texture of 18.6: the GLSL twin of renderer::procedural::cellular (the same
// exact ring search, checked against the CPU by a compute test). The includer declares the
// feature points' storage buffer before including:
//   layout(set = S, binding = B, std430) readonly buffer CellPoints {
//       uint cells; vec2 points[];   // point of cell (i, j) at j * cells + i, in [0, 1)^2
//   } cellPoints;   (std430 puts points at offset 8)

// Metrics: 0 Euclidean, 1 Manhattan, 2 Minkowski with exponent s (18.9).
float cellDistance(vec2 d, int metric, float s) {
    vec2 a = abs(d);
    if (metric == 0) {
        return length(a);
    }
    if (metric == 1) {
        return a.x + a.y;
    }
    float m = max(a.x, a.y);
    if (m == 0.0) {
        return 0.0;
    }
    return m * pow(pow(a.x / m, s) + pow(a.y / m, s), 1.0 / s);
}

void cellInsert(inout vec3 best, float d) {
    if (d < best.x) {
        best = vec3(d, best.x, best.y);
    } else if (d < best.y) {
        best = vec3(best.x, d, best.y);
    } else if (d < best.z) {
        best.z = d;
    }
}

// (F1, F2, F3) at p (period 1 on both axes), rings of cells until the next cannot hold a
// nearer point (every metric is at least the Chebyshev distance). At most 8 rings.
vec3 cellular(vec2 p, int metric, float s) {
    int n = int(cellPoints.cells);
    vec2 q = fract(p) * float(n);
    ivec2 c = ivec2(floor(q));
    vec3 best = vec3(1e30);
    for (int r = 0; r <= min(n, 8); r++) {
        for (int dj = -r; dj <= r; dj++) {
            for (int di = -r; di <= r; di++) {
                if (max(abs(di), abs(dj)) != r) {
                    continue;
                }
                ivec2 ij = c + ivec2(di, dj);
                // ij >= -8: offset to non-negative before the modulo (% of negatives is
                // undefined in GLSL).
                ivec2 w = (ij + ivec2(16 * n)) % n;
                vec2 img = cellPoints.points[w.y * n + w.x] * float(n) + vec2(ij - w);
                cellInsert(best, cellDistance(img - q, metric, s) / float(n));
            }
        }
        if (best.z <= float(r) / float(n)) {
            break;
        }
    }
    return best;
}
