// Perlin gradient noise of 18.4: the GLSL twin of renderer::procedural::noise (checked within
// 1e-5 by a compute test). The includer declares the tables' storage buffer before including:
//   layout(set = S, binding = B, std430) readonly buffer NoiseTables {
//       uint perm[256]; vec4 g2[256]; vec4 g3[256]; vec4 g4[256];
//   } noiseTables;
// built by Perlin::table_words() from the seed.

// The book's falloff 1 - 3t^2 + 2|t|^3 on |t| <= 1 (the book's code tests t <= 1).
float noiseDrop(float t) {
    float a = abs(t);
    return a <= 1.0 ? 1.0 + a * a * (2.0 * a - 3.0) : 0.0;
}

int noiseP(int i) {
    return int(noiseTables.perm[i & 255]);
}

float noise2(vec2 p) {
    vec2 b = floor(p);
    ivec2 i0 = ivec2(b);
    float sum = 0.0;
    for (int dj = 0; dj < 2; dj++) {
        for (int di = 0; di < 2; di++) {
            vec2 d = p - (b + vec2(di, dj));
            int h = noiseP(noiseP(i0.x + di) + i0.y + dj);
            sum += dot(noiseTables.g2[h].xy, d) * noiseDrop(d.x) * noiseDrop(d.y);
        }
    }
    return sum;
}

float noise3(vec3 p) {
    vec3 b = floor(p);
    ivec3 i0 = ivec3(b);
    float sum = 0.0;
    for (int dk = 0; dk < 2; dk++) {
        for (int dj = 0; dj < 2; dj++) {
            for (int di = 0; di < 2; di++) {
                vec3 d = p - (b + vec3(di, dj, dk));
                int h = noiseP(noiseP(noiseP(i0.x + di) + i0.y + dj) + i0.z + dk);
                sum += dot(noiseTables.g3[h].xyz, d) * noiseDrop(d.x) * noiseDrop(d.y) * noiseDrop(d.z);
            }
        }
    }
    return sum;
}

float noise4(vec4 p) {
    vec4 b = floor(p);
    ivec4 i0 = ivec4(b);
    float sum = 0.0;
    for (int c = 0; c < 16; c++) {
        ivec4 o = ivec4(c & 1, (c >> 1) & 1, (c >> 2) & 1, (c >> 3) & 1);
        vec4 d = p - (b + vec4(o));
        int h = noiseP(noiseP(noiseP(noiseP(i0.x + o.x) + i0.y + o.y) + i0.z + o.z) + i0.w + o.w);
        sum += dot(noiseTables.g4[h], d) * noiseDrop(d.x) * noiseDrop(d.y) * noiseDrop(d.z) * noiseDrop(d.w);
    }
    return sum;
}

// The offset between noise3D's components (the book's `large`), as LARGE in Rust.
const vec3 NOISE_LARGE = vec3(1739.0 / 16.0, 2843.0 / 16.0, 3571.0 / 16.0);

// The four components the noise textures hold: noise at p + k * large, k = -1, 0, 1, 2.
vec4 noise4c(vec3 p) {
    return vec4(noise3(p - NOISE_LARGE), noise3(p), noise3(p + NOISE_LARGE), noise3(p + 2.0 * NOISE_LARGE));
}

// (18.3) with `octaves` terms.
float fbm3(vec3 p, int octaves) {
    float sum = 0.0;
    float f = 1.0;
    for (int i = 0; i < octaves; i++) {
        sum += noise3(p * f) / f;
        f *= 2.0;
    }
    return sum;
}

// (18.4) with `octaves` terms.
float turbulence3(vec3 p, int octaves) {
    float sum = 0.0;
    float f = 1.0;
    for (int i = 0; i < octaves; i++) {
        sum += abs(noise3(p * f)) / f;
        f *= 2.0;
    }
    return sum;
}

// 3D noise with period `period` on every axis (lattice indices wrap before the hash), as
// Perlin::noise_tiled: the content of the periodic noise volumes.
float noise3Tiled(vec3 p, int period) {
    vec3 b = floor(p);
    ivec3 i0 = ivec3(b);
    float sum = 0.0;
    for (int dk = 0; dk < 2; dk++) {
        for (int dj = 0; dj < 2; dj++) {
            for (int di = 0; di < 2; di++) {
                vec3 d = p - (b + vec3(di, dj, dk));
                // Offset to non-negative before the modulo (% of negatives is undefined).
                ivec3 w = (i0 + ivec3(di, dj, dk) + 4096 * period) % period;
                int h = noiseP(noiseP(noiseP(w.x) + w.y) + w.z);
                sum += dot(noiseTables.g3[h].xyz, d) * noiseDrop(d.x) * noiseDrop(d.y) * noiseDrop(d.z);
            }
        }
    }
    return sum;
}

vec4 noise4cTiled(vec3 p, int period) {
    return vec4(noise3Tiled(p - NOISE_LARGE, period), noise3Tiled(p, period),
                noise3Tiled(p + NOISE_LARGE, period), noise3Tiled(p + 2.0 * NOISE_LARGE, period));
}
