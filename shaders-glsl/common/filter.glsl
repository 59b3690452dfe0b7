// Chapter 15's filters, shared by the fragment pass (filter.frag) and its compute twin
// (filter.comp): OP, a specialization constant, picks the filter, so each pipeline holds one
// filter's code (the others are folded away when the pipeline is created). Every tap reads
// texel for texel with texelFetch, the coordinate clamped to the edge (a replicated border);
// renderer/src/imgproc is the CPU reference with the same taps, weights and order.
layout(constant_id = 0) const int OP = 0;

layout(set = 0, binding = 0) uniform sampler2D src;
// The old film's maps (15.7), FILM_MAP^2 texels of R32F, read texel for texel.
layout(set = 0, binding = 1) uniform sampler2D scratchMap;
layout(set = 0, binding = 2) uniform sampler2D blipMap;

layout(push_constant) uniform FilterPush {
    ivec2 size; // the picture, pixels
    ivec2 dir;  // a separable pass's tap direction
    vec4 a;
    vec4 b;
    ivec4 m;
} p;

const int FILM_MAP = 256;

vec4 tap(ivec2 q) {
    return texelFetch(src, clamp(q, ivec2(0), p.size - 1), 0);
}

// The book's grey weights, not Rec. 601's.
float grey(vec4 c) {
    return c.r * 0.3 + c.g * 0.59 + c.b * 0.11;
}

// 3x3 kernels as printed (top row first), applied by correlation: k[3r + c] weighs the tap
// at (x + c - 1, y + r - 1), y down.
const float CENTRAL_X[9] = float[](0, 0, 0, -1, 0, 1, 0, 0, 0);
const float CENTRAL_Y[9] = float[](0, 1, 0, 0, 0, 0, 0, -1, 0);
const float PREWITT_X[9] = float[](-1, 0, 1, -1, 0, 1, -1, 0, 1);
const float PREWITT_Y[9] = float[](1, 1, 1, 0, 0, 0, -1, -1, -1);
const float SOBEL_X[9] = float[](-1, 0, 1, -2, 0, 2, -1, 0, 1);
const float SOBEL_Y[9] = float[](1, 2, 1, 0, 0, 0, -1, -2, -1);
const float LAPLACIAN_4[9] = float[](0, -1, 0, -1, 4, -1, 0, -1, 0);
const float LAPLACIAN_8[9] = float[](-1, -1, -1, -1, 8, -1, -1, -1, -1);
// 15.19 with all nine taps (ERRATUM: the book's shader reads (x-1, y+1) twice, never (x+1, y+1)).
const float SHARPEN[9] = float[](-1, -1, -1, -1, 9, -1, -1, -1, -1);

float grey3(ivec2 q, const float k[9]) {
    float v = 0.0;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            if (k[3 * r + c] != 0.0) {
                v += k[3 * r + c] * grey(tap(q + ivec2(c - 1, r - 1)));
            }
        }
    }
    return v;
}

// 15.3: rgbToHsv as the book's shader has it (hue not wrapped; a channel within eps of the
// max counts as the max); a grey gets h = 0 where the book divides 0 by 0.
vec3 rgbToHsv(vec3 c, float eps) {
    float mn = min(min(c.r, c.g), c.b);
    float mx = max(max(c.r, c.g), c.b);
    float delta = mx - mn;
    if (mx <= 0.001) {
        return vec3(0.0, 0.0, mx);
    }
    float s = delta / mx;
    float h;
    if (delta == 0.0) {
        h = 0.0;
    } else if (abs(c.r - mx) < eps) {
        h = (c.g - c.b) / delta;
    } else if (abs(c.g - mx) < eps) {
        h = 2.0 + (c.b - c.r) / delta;
    } else {
        h = 4.0 + (c.r - c.g) / delta;
    }
    return vec3(h / 6.0, s, mx);
}

vec3 hsvToRgb(vec3 c) {
    float h = c.x, s = c.y, v = c.z;
    if (s < 0.001) {
        return vec3(v);
    }
    h *= 6.0;
    float fi = floor(h);
    int i = int(fi);
    float f = h - fi;
    float pp = v * (1.0 - s);
    float q = v * (1.0 - s * f);
    float t = v * (1.0 - s * (1.0 - f));
    if (i == 0) return vec3(v, t, pp);
    if (i == 1) return vec3(q, v, pp);
    if (i == 2) return vec3(pp, v, t);
    if (i == 3) return vec3(pp, q, v);
    if (i == 4) return vec3(t, pp, v);
    return vec3(v, pp, q);
}

// The generator's weight of tap x (15.6): exp(-x^2 / (2 s^2)) / (c0 + 2 sum c_x).
float gaussSum(int r, float s) {
    float sum = 0.0;
    for (int x = 1; x <= r; x++) {
        sum += exp(-float(x * x) / (2.0 * s * s));
    }
    return 1.0 + 2.0 * sum;
}

// (15.20): exp(-k1 d^2 - k2 |ci.rgb - c0.rgb|^2).
float bilateralWeight(float d2, vec4 c0, vec4 ci) {
    vec3 d = ci.rgb - c0.rgb;
    return exp(-p.a.x * d2 - p.a.y * (d.r * d.r + d.g * d.g + d.b * d.b));
}

int filmTexel(int v, int size, float off) {
    return ((v * FILM_MAP) / size + int(off)) % FILM_MAP;
}

vec4 filterAt(ivec2 q) {
    vec4 c = tap(q);
    if (OP == 0) { // sepia (15.2)
        float l = grey(c);
        return vec4(vec3(1.0, 0.89, 0.54) * l, c.a);
    } else if (OP == 1) { // selective saturation (15.3)
        vec3 hsv = rgbToHsv(c.rgb, p.a.x);
        float h = hsv.x, eps = p.a.x;
        if (abs(h) < eps || abs(h - 1.0 / 6.0) < eps || abs(h - 1.0) < eps) {
            hsv.y *= p.a.y;
        } else {
            hsv.y *= p.a.z;
        }
        return vec4(hsvToRgb(hsv), c.a);
    } else if (OP == 2) { // central differences, Prewitt, Sobel (15.4)
        float gx, gy;
        if (p.m.x == 0) {
            gx = grey3(q, CENTRAL_X);
            gy = grey3(q, CENTRAL_Y);
        } else if (p.m.x == 1) {
            gx = grey3(q, PREWITT_X);
            gy = grey3(q, PREWITT_Y);
        } else {
            gx = grey3(q, SOBEL_X);
            gy = grey3(q, SOBEL_Y);
        }
        float v = p.m.y == 1 ? gx
            : p.m.y == 2 ? gy
            : p.m.y == 3 ? abs(gx)
            : p.m.y == 4 ? abs(gy)
            : sqrt(gx * gx + gy * gy);
        return vec4(vec3(v), c.a);
    } else if (OP == 3) { // Laplacians L1, L2 (15.10, 15.11)
        float v = p.m.x == 8 ? grey3(q, LAPLACIAN_8) : grey3(q, LAPLACIAN_4);
        v = p.m.y == 0 ? v : p.m.y == 2 ? v + 0.5 : abs(v);
        return vec4(vec3(v), c.a);
    } else if (OP == 4) { // emboss (15.12): its three non-zero taps, 0.5 grey bias
        float v = 2.0 * grey(tap(q + ivec2(-1, -1))) - grey(c) - grey(tap(q + ivec2(1, 1)));
        return vec4(vec3(v + 0.5), c.a);
    } else if (OP == 5) { // box (15.13)
        int r = p.m.x;
        vec4 s = vec4(0.0);
        for (int j = -r; j <= r; j++) {
            for (int i = -r; i <= r; i++) {
                s += tap(q + ivec2(i, j));
            }
        }
        return s / float((2 * r + 1) * (2 * r + 1));
    } else if (OP == 6) { // one separable Gaussian pass (15.16-15.18)
        int r = p.m.x;
        float sg = p.a.x;
        float sum = gaussSum(r, sg);
        vec4 s = c * (1.0 / sum);
        for (int k = 1; k <= r; k++) {
            float w = exp(-float(k * k) / (2.0 * sg * sg)) / sum;
            s += (tap(q + k * p.dir) + tap(q - k * p.dir)) * w;
        }
        return s;
    } else if (OP == 7) { // direct 2D Gaussian (15.15)
        int r = p.m.x;
        float sg = p.a.x;
        float sum = gaussSum(r, sg);
        float w[65];
        for (int k = 0; k <= r; k++) {
            w[k] = exp(-float(k * k) / (2.0 * sg * sg)) / sum;
        }
        vec4 s = vec4(0.0);
        for (int j = -r; j <= r; j++) {
            for (int i = -r; i <= r; i++) {
                s += tap(q + ivec2(i, j)) * (w[abs(i)] * w[abs(j)]);
            }
        }
        return s;
    } else if (OP == 8) { // old film (15.7)
        vec4 clr = tap(q + p.m.xy);
        float scratch = texelFetch(scratchMap, ivec2(filmTexel(q.x, p.size.x, p.b.z),
                                                     filmTexel(q.y, p.size.y, p.b.w)), 0).r;
        float blip = texelFetch(blipMap, ivec2(filmTexel(q.x, p.size.x, p.b.x),
                                               filmTexel(q.y, p.size.y, p.b.y)), 0).r;
        return vec4(vec3(grey(clr) * p.a.x * scratch * blip), c.a);
    } else if (OP == 9) { // sharpen (15.19)
        vec4 s = vec4(0.0);
        for (int r = 0; r < 3; r++) {
            for (int k = 0; k < 3; k++) {
                s += SHARPEN[3 * r + k] * tap(q + ivec2(k - 1, r - 1));
            }
        }
        return s;
    } else if (OP == 10) { // 2D bilateral (15.20)
        int r = p.m.x;
        vec4 s = vec4(0.0);
        float ws = 0.0;
        for (int j = -r; j <= r; j++) {
            for (int i = -r; i <= r; i++) {
                vec4 ci = tap(q + ivec2(i, j));
                float w = bilateralWeight(float(i * i + j * j), c, ci);
                s += w * ci;
                ws += w;
            }
        }
        return s / ws;
    } else if (OP == 11) { // the book's bilateral: taps (0, i), its y up = the rows above
        vec4 s = vec4(0.0);
        float ws = 0.0;
        for (int i = 0; i < 4; i++) {
            vec4 ci = tap(q - ivec2(0, i));
            float w = bilateralWeight(float(i * i), c, ci);
            s += w * ci;
            ws += w;
        }
        return s / ws;
    }
    return c;
}
