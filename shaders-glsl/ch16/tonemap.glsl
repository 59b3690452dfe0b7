// Sec. 16.11: HDR luminance, bright pass and tone-mapping operators, GLSL twin of
// renderer::effects::tonemap.
#ifndef HDR_TONEMAP_GLSL
#define HDR_TONEMAP_GLSL

const vec3 HDR_LUMINANCE = vec3(0.27, 0.67, 0.06);
const float HDR_LOG_DELTA = 1e-4;

float hdr_luminance(vec3 c) {
    return dot(HDR_LUMINANCE, c);
}

// op: 0 x/(x+1), 1 1 - exp(-k x), 2 (16.25) filmic (display-encoded), 3 ACES fit.
float hdr_tonemap(int op, float x, float k) {
    x = max(x, 0.0);
    if (op == 0) {
        return x / (x + 1.0);
    } else if (op == 1) {
        return 1.0 - exp(-k * x);
    } else if (op == 2) {
        x = max(x - 0.004, 0.0);
        return (6.2 * x * x + 0.5 * x) / (6.2 * x * x + 1.7 * x + 0.06);
    }
    return clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

#endif
