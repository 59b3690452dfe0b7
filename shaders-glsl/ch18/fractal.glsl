// The Mandelbrot (18.1) and Julia (18.2) iterations of the book's shaders:
// z <- (x^2 - y^2 + c.x, 2xy + c.y) up to MAX_ITER times; the first 0-based iteration after
// whose update |z|^2 >= bound^2 is the escape index, colour palette(i / MAX_ITER); black
// inside. Every operation is `precise` (no fused multiply-add), so the orbit is the CPU's
// (renderer::procedural::fractal) operation for operation, in float, or in double where the
// includer defines FRACTAL_DOUBLE (shaderFloat64).
//
// The includer declares, before including: the specialization constants JULIA (0/1),
// COLOURING (0 banded, 1 smooth, 2 count: R = index + 1 (0 inside), G = |z|^2, for checks;
// 3 difference, double only: the float and double indices compared) and MAX_ITER; and
//   layout(set = 0, binding = 1) uniform View {
//       vec4 centre;  // xy: the high float parts, zw: the low parts (centre = hi + lo)
//       vec4 scale;   // x: plane units per pixel (hi), y: (lo), z: bound^2, w: height
//       vec4 c;       // Julia's c as hi (xy) + lo (zw)
//       vec4 size;    // xy: width, height in pixels
//   } view;
//   layout(set = 0, binding = 0) uniform sampler2D palette;   // 256 x 1

// The escape index (-1 inside) and |z|^2 there.
struct Orbit {
    int index;
    float modulus2;
};

Orbit orbitFloat(vec2 z, vec2 c) {
    precise float x = z.x;
    precise float y = z.y;
    precise float m2 = x * x + y * y;
    float b2 = view.scale.z;
    for (int i = 0; i < MAX_ITER; i++) {
        precise float nx = x * x - y * y + c.x;
        precise float ny = 2.0 * x * y + c.y;
        x = nx;
        y = ny;
        m2 = x * x + y * y;
        if (m2 >= b2) {
            return Orbit(i, m2);
        }
    }
    return Orbit(-1, m2);
}

// The point under pixel `pixel` (window coordinates, y down; the plane's imaginary axis up),
// as PlaneView::point_in computes it: centre + (pixel - size/2) * scale.
vec2 pointFloat(vec2 pixel) {
    precise vec2 off = pixel - 0.5 * view.size.xy;
    precise float x = view.centre.x + off.x * view.scale.x;
    precise float y = view.centre.y - off.y * view.scale.x;
    return vec2(x, y);
}

#ifdef FRACTAL_DOUBLE
Orbit orbitDouble(dvec2 z, dvec2 c) {
    precise double x = z.x;
    precise double y = z.y;
    precise double m2 = x * x + y * y;
    double b2 = double(view.scale.z);
    for (int i = 0; i < MAX_ITER; i++) {
        precise double nx = x * x - y * y + c.x;
        precise double ny = 2.0LF * x * y + c.y;
        x = nx;
        y = ny;
        m2 = x * x + y * y;
        if (m2 >= b2) {
            return Orbit(i, float(m2));
        }
    }
    return Orbit(-1, float(m2));
}

dvec2 pointDouble(vec2 pixel) {
    precise dvec2 centre = dvec2(view.centre.xy) + dvec2(view.centre.zw);
    precise double s = double(view.scale.x) + double(view.scale.y);
    precise dvec2 off = dvec2(pixel) - 0.5LF * dvec2(view.size.xy);
    precise double x = centre.x + off.x * s;
    precise double y = centre.y - off.y * s;
    return dvec2(x, y);
}
#endif

vec4 shadeOrbit(Orbit o) {
    if (COLOURING == 2) {
        return vec4(float(o.index + 1), o.modulus2, 0.0, 1.0);
    }
    if (o.index < 0) {
        return vec4(0.0, 0.0, 0.0, 1.0);
    }
    float t = float(o.index) / float(MAX_ITER);
    if (COLOURING == 1) {
        // nu = i + 1 - log2(ln |z|): continuous across the bands.
        float nu = float(o.index) + 1.0 - log2(max(0.5 * log(max(o.modulus2, 1.0000001)), 1e-30));
        t = nu / float(MAX_ITER);
    }
    return vec4(texture(palette, vec2(fract(t), 0.5)).rgb, 1.0);
}

// The colour of window pixel `pixel` (its centre).
vec4 fractalColour(vec2 pixel) {
#ifdef FRACTAL_DOUBLE
    dvec2 p = pointDouble(pixel);
    dvec2 jc = dvec2(view.c.xy) + dvec2(view.c.zw);
    Orbit od = JULIA == 1 ? orbitDouble(p, jc) : orbitDouble(dvec2(0.0), p);
    if (COLOURING == 3) {
        vec2 pf = pointFloat(pixel);
        Orbit of = JULIA == 1 ? orbitFloat(pf, vec2(view.c.xy)) : orbitFloat(vec2(0.0), pf);
        vec3 base = shadeOrbit(Orbit(od.index, od.modulus2)).rgb;
        // Where float and double disagree: red, brighter the larger the disagreement.
        if (of.index != od.index) {
            float d = abs(float(of.index - od.index)) / float(MAX_ITER);
            return vec4(0.5 + 0.5 * sqrt(d), 0.0, 0.0, 1.0);
        }
        return vec4(0.35 * dot(base, vec3(0.333)) * vec3(1.0), 1.0);
    }
    return shadeOrbit(od);
#else
    vec2 p = pointFloat(pixel);
    Orbit o = JULIA == 1 ? orbitFloat(p, vec2(view.c.xy)) : orbitFloat(vec2(0.0), p);
    return shadeOrbit(o);
#endif
}
