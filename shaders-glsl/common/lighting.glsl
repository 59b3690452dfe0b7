// Lighting models of chapter 13 (13.1-13.11, 13.13-13.15) and the 14.1 shaders: GLSL twins of
// the Rust module renderer::lighting::models, with the same names, parameter order and f32
// operations in the same order (the GPU-vs-CPU test compares shade_model pixel by pixel).
//
// Inputs are unit vectors: n normal, v to the eye, l to the light, t tangent, b binormal.
// Nothing returns NaN or inf for unit inputs: degenerate half vectors, grazing angles and zero
// denominators are guarded, and pow never sees a negative base or 0^0 (pow_safe).
// shade_model: I = ka Ia + f_att(d) Il * direct(model); see renderer::lighting::models.
#ifndef LIGHTING_GLSL
#define LIGHTING_GLSL

const float LIGHTING_PI = 3.14159265358979;

#define MODEL_LAMBERT 0
#define MODEL_LAMBERT_WRAP 1
#define MODEL_PHONG 2
#define MODEL_BLINN_PHONG 3
#define MODEL_PHONG_NORMALIZED 4
#define MODEL_BLINN_PHONG_NORMALIZED 5
#define MODEL_WARD 6
#define MODEL_WARD_ANISOTROPIC 7
#define MODEL_MINNAERT 8
#define MODEL_LOMMEL_SEELIGER 9
#define MODEL_RIM 10
#define MODEL_STRAUSS 11
#define MODEL_ANISOTROPIC 12
#define MODEL_OREN_NAYAR 13
#define MODEL_COOK_TORRANCE 14
#define MODEL_ASHIKHMIN_SHIRLEY 15

const float STRAUSS_K = 0.1;
const float STRAUSS_KF = 1.12;
const float STRAUSS_KS = 1.01;
const float ASHIKHMIN_SHIRLEY_DIFFUSE = 28.0 / (23.0 * LIGHTING_PI);

// One parameter block for every model (std140, 176 bytes); twin of the Rust ModelParams.
struct ModelParams {
    ivec4 model;     //   0: x = model id (MODEL_*)
    vec4 surface;    //  16: rgb = surface colour C (C_d of A-S, c of Strauss)
    vec4 specular;   //  32: rgb = specular colour C_s (C_rim for rim, Strauss tint)
    vec4 ambient;    //  48: rgb = ambient colour I_a
    vec4 light;      //  64: rgb = light colour I_l
    vec4 k;          //  80: ka, kd, ks (k_rim for rim), exponent p
    vec4 shape;      //  96: roughness (Ward k, Minnaert k, O-N sigma, C-T m), wrap b, rim b, rim p
    vec4 aniso;      // 112: Ward k_t, k_b, A-S e_t, e_b
    vec4 strauss;    // 128: Strauss smoothness s, metalness m, transparency t, unused
    vec4 f0;         // 144: rgb = Schlick F0 (C-T F0, A-S R_s)
    vec4 atten;      // 160: a_c, a_l, a_q, light distance d
};

// ---- helpers ---------------------------------------------------------------------------------

float pow_safe(float x, float y) {
    if (y == 0.0) {
        return 1.0;
    }
    if (x <= 0.0) {
        return 0.0;
    }
    return pow(x, y);
}

float lighting_pow5(float x) {
    float x2 = x * x;
    return x2 * x2 * x;
}

vec3 halfway(vec3 v, vec3 l) {
    vec3 s = l + v;
    float d = dot(s, s);
    if (d > 1e-12) {
        return s * (1.0 / sqrt(d));
    }
    return vec3(0.0);
}

vec3 reflect_light(vec3 n, vec3 l) {
    return n * (2.0 * dot(n, l)) - l;
}

// ---- 13.1-13.8 -------------------------------------------------------------------------------

float lambert(vec3 n, vec3 l) {
    return max(dot(n, l), 0.0);
}

float lambert_wrap(vec3 n, vec3 l, float b) {
    return max(dot(n, l) + b, 0.0) / (1.0 + b);
}

float phong(vec3 n, vec3 v, vec3 l, float p) {
    // ERRATUM (14.1.2): printed shader dots r with n; used (r,v) of (13.5).
    return pow_safe(max(dot(reflect_light(n, l), v), 0.0), p);
}

float blinn_phong(vec3 n, vec3 v, vec3 l, float p) {
    return pow_safe(max(dot(n, halfway(v, l)), 0.0), p);
}

float phong_normalized(vec3 n, vec3 v, vec3 l, float p) {
    // ERRATUM (14.1.5): printed (n+1)/(2pi) with n the exponent; used (p+1)/(2pi).
    return (p + 1.0) / (2.0 * LIGHTING_PI) * phong(n, v, l, p);
}

float blinn_phong_normalized(vec3 n, vec3 v, vec3 l, float p) {
    // ERRATUM (14.1.5): printed (n+8)/(8pi) with n the exponent; used (p+8)/(8pi).
    return (p + 8.0) / (8.0 * LIGHTING_PI) * blinn_phong(n, v, l, p);
}

float ward(vec3 n, vec3 v, vec3 l, float k) {
    float nh = dot(n, halfway(v, l));
    if (nh <= 0.0) {
        return 0.0;
    }
    float nh2 = nh * nh;
    return exp(-k * (max(1.0 - nh2, 0.0) / max(nh2, 1e-8)));
}

float ward_anisotropic(vec3 n, vec3 v, vec3 l, vec3 t, vec3 b, float kt, float kb) {
    // ERRATUM (13.11.1): printed exp -(k_t(h,t)^2) - (k_b(h,b)^2) (misplaced bracket, no
    // 1/(n,h)^2, no I_l); used exp(-(k_t(h,t)^2 + k_b(h,b)^2)/(n,h)^2) of Ward 1992,
    // which is (13.10) for k_t = k_b.
    vec3 h = halfway(v, l);
    float nh = dot(n, h);
    if (nh <= 0.0) {
        return 0.0;
    }
    float ht = dot(h, t);
    float hb = dot(h, b);
    return exp(-((kt * (ht * ht) + kb * (hb * hb)) / max(nh * nh, 1e-8)));
}

float minnaert(vec3 n, vec3 v, vec3 l, float k) {
    // The book's velvet variant of Minnaert 1941 ((n,l)^k (n,v)^(k-1)); kept as printed.
    float nl = max(dot(n, l), 0.0);
    float nv = clamp(dot(n, v), 0.0, 1.0);
    return pow_safe(nl, 1.0 + k) * pow_safe(1.0 - nv, 1.0 - k);
}

float lommel_seeliger(vec3 n, vec3 v, vec3 l) {
    float nl = max(dot(n, l), 0.0);
    float nv = max(dot(n, v), 0.0);
    float d = nl + nv;
    if (d > 0.0) {
        return nl / d;
    }
    return 0.0;
}

float rim(vec3 n, vec3 v, float bias, float power) {
    return pow_safe(1.0 + bias - max(dot(n, v), 0.0), power);
}

// min(1, 1/(ac + al d + aq d^2)) written as 1/max(1, denom).
float attenuation(float d, float ac, float al, float aq) {
    return 1.0 / max(ac + al * d + aq * d * d, 1.0);
}

// ---- 13.9 Fresnel ----------------------------------------------------------------------------

float fresnel_linear(float cosTheta) {
    return 1.0 - clamp(cosTheta, 0.0, 1.0);
}

float fresnel_inverse_pow5(float cosTheta) {
    return 1.0 / lighting_pow5(1.0 + clamp(cosTheta, 0.0, 1.0));
}

vec3 fresnel_schlick(vec3 f0, float cosTheta) {
    return f0 + (vec3(1.0) - f0) * lighting_pow5(1.0 - clamp(cosTheta, 0.0, 1.0));
}

// ---- 13.10 Strauss ---------------------------------------------------------------------------

float strauss_fresnel(float x) {
    float dx = x - STRAUSS_KF;
    float d1 = 1.0 - STRAUSS_KF;
    float kf2 = STRAUSS_KF * STRAUSS_KF;
    return (1.0 / (dx * dx) - 1.0 / kf2) / (1.0 / (d1 * d1) - 1.0 / kf2);
}

float strauss_shadow(float x) {
    float dx = x - STRAUSS_KS;
    float d1 = 1.0 - STRAUSS_KS;
    float ks2 = STRAUSS_KS * STRAUSS_KS;
    return (1.0 / (d1 * d1) - 1.0 / (dx * dx)) / (1.0 / (d1 * d1) - 1.0 / ks2);
}

float angle_fraction(float cosTheta) {
    return acos(clamp(cosTheta, 0.0, 1.0)) * (2.0 / LIGHTING_PI);
}

vec3 strauss(vec3 n, vec3 v, vec3 l, vec3 c, vec3 tint, float s, float m, float t) {
    float nl = dot(n, l);
    float nv = dot(n, v);
    // ERRATUM (13.10): printed fresnel((n,l)), shadow((n,l)), shadow((n,v)); Strauss 1990
    // takes the angle over pi/2 (fresnel 0 and shadow 1 at normal incidence); used that.
    float xl = angle_fraction(nl);
    float xv = angle_fraction(nv);
    float f = strauss_fresnel(xl);
    float s3 = s * s * s;
    float rd = (1.0 - s3) * (1.0 - t);
    vec3 diff = c * (max(nl, 0.0) * (1.0 - m * s) * rd);
    float r = (1.0 - t) - rd;
    float j = f * strauss_shadow(xl) * strauss_shadow(xv);
    float refl = min(r + j * (r + STRAUSS_K), 1.0);
    vec3 cs = vec3(1.0) + (c - vec3(1.0)) * (m * (1.0 - f));
    // ERRATUM (13.20): printed -(h,v) with h the halfway vector; the shader's and Strauss'
    // h is reflect(l, n) = -r, so used max((r,v), 0)^(3/(1-s)) (1 - s >= 1e-3).
    float rv = max(dot(reflect_light(n, l), v), 0.0);
    vec3 spec = cs * (refl * pow_safe(rv, 3.0 / max(1.0 - s, 1e-3)));
    return max(diff, vec3(0.0)) + max(spec, vec3(0.0)) * tint;
}

// ---- 13.11 anisotropic -----------------------------------------------------------------------

// (diffuse, specular) of the fibre model (13.31).
vec2 anisotropic(vec3 v, vec3 l, vec3 t, float p) {
    float lt = dot(l, t);
    vec3 h = halfway(v, l);
    float ht = dot(h, t);
    float diff = sqrt(max(1.0 - lt * lt, 0.0));
    float spec = 0.0;
    if (dot(h, h) > 0.5) {
        spec = pow_safe(max(1.0 - ht * ht, 0.0), 0.5 * p);
    }
    return vec2(diff, spec);
}

// ---- 13.13 Oren-Nayar ------------------------------------------------------------------------

vec2 oren_nayar_ab(float sigma) {
    float r2 = sigma * sigma;
    return vec2(1.0 - 0.5 * r2 / (r2 + 0.33), 0.45 * r2 / (r2 + 0.09));
}

float oren_nayar(vec3 n, vec3 v, vec3 l, float sigma) {
    // ERRATUM (13.40): printed (A + B max(0, cos)) sin a tan b (bracket closes early); used
    // A + B max(0, cos) sin a tan b of Oren-Nayar 1994.
    float nl = dot(n, l);
    float nv = dot(n, v);
    float den = (1.0 - nv * nv) * (1.0 - nl * nl);
    float cx = 0.0;
    if (den > 1e-12) {
        cx = clamp((dot(v, l) - nl * nv) / sqrt(den), 0.0, 1.0);
    }
    float ca = clamp(max(nl, nv), 0.0, 1.0);
    float cb = clamp(min(nl, nv), 0.0, 1.0);
    float ca2 = ca * ca;
    float cb2 = cb * cb;
    // sin a tan b by (14.5) with the 14.1.6 shader's +0.001, keeping grazing views finite.
    float dx = sqrt((1.0 - ca2) * (1.0 - cb2) / (cb2 + 0.001));
    vec2 ab = oren_nayar_ab(sigma);
    return max(nl, 0.0) * (ab.x + ab.y * cx * dx);
}

// ---- 13.14 Cook-Torrance ---------------------------------------------------------------------

float beckmann(float nh, float m) {
    if (nh <= 1e-4) {
        return 0.0;
    }
    float r2 = m * m;
    float nh2 = nh * nh;
    return exp(-(1.0 - nh2) / (nh2 * r2)) / (r2 * nh2 * nh2);
}

float cook_torrance_g(vec3 n, vec3 v, vec3 l) {
    vec3 h = halfway(v, l);
    float vh = dot(v, h);
    if (vh <= 1e-6) {
        return 0.0;
    }
    float x = 2.0 * max(dot(n, h), 0.0) / vh;
    return min(1.0, min(x * max(dot(n, l), 0.0), x * max(dot(n, v), 0.0)));
}

vec3 cook_torrance(vec3 n, vec3 v, vec3 l, float m, vec3 f0) {
    float nl = dot(n, l);
    float nv = dot(n, v);
    vec3 h = halfway(v, l);
    float vh = dot(v, h);
    if (nl <= 0.0 || nv <= 1e-6 || vh <= 1e-6) {
        return vec3(0.0);
    }
    float nh = dot(n, h);
    float d = beckmann(nh, m);
    float x = 2.0 * nh / vh;
    float g = min(1.0, min(x * nl, x * nv));
    // ERRATUM (14.1.7): printed Schlick at (n,v); Cook-Torrance 1982 evaluates F at (v,h)
    // (reciprocal); used (v,h). max(0,(n,l))/(n,l) = 1 for nl > 0.
    return fresnel_schlick(f0, vh) * (d * g / nv);
}

// ---- 13.15 Ashikhmin-Shirley -----------------------------------------------------------------

vec3 ashikhmin_shirley(vec3 n, vec3 v, vec3 l, vec3 t, vec3 b, vec3 cd, vec3 rs,
                       float et, float eb) {
    float nl = max(dot(n, l), 0.0);
    float nv = max(dot(n, v), 0.0);
    if (nl <= 0.0) {
        return vec3(0.0);
    }
    vec3 h = halfway(v, l);
    float nh = max(dot(n, h), 0.0);
    float hl = max(dot(h, l), 0.0);
    vec3 rd = cd * (vec3(1.0) - rs)
        * (ASHIKHMIN_SHIRLEY_DIFFUSE
           * (1.0 - lighting_pow5(1.0 - 0.5 * nv))
           * (1.0 - lighting_pow5(1.0 - 0.5 * nl)));
    vec3 is = vec3(0.0);
    if (nh > 0.0 && hl > 1e-6) {
        float ht = dot(h, t);
        float hb = dot(h, b);
        // (13.52) exponent with (h,t)^2 + (h,b)^2 = 1 - (n,h)^2 for an orthonormal frame.
        float w = ht * ht + hb * hb;
        float e = 0.5 * (et + eb);
        if (w > 1e-12) {
            e = (et * (ht * ht) + eb * (hb * hb)) / w;
        }
        // ERRATUM (14.1.8): printed A = sqrt((e_t+1)(e_b+1)/(8pi)); used
        // sqrt((e_t+1)(e_b+1))/(8pi) of (13.54) and Ashikhmin-Shirley 2000.
        float d = sqrt((et + 1.0) * (eb + 1.0)) * pow_safe(nh, e);
        is = fresnel_schlick(rs, hl) * (d / (8.0 * LIGHTING_PI) / (hl * max(nl, nv)));
    }
    return (rd + is) * nl;
}

// ---- dispatch --------------------------------------------------------------------------------

// shade_model_id takes the model apart from p so that a shader can pass a specialization
// constant: a model chosen by a uniform is a branch on a uniform, which lavapipe answers by
// recompiling the shader whenever the uniform's buffer is rebound (uniform inlining).
vec3 shade_model_id(int model, ModelParams p, vec3 n, vec3 v, vec3 l, vec3 t, vec3 b) {
    vec3 c = p.surface.rgb;
    vec3 cs = p.specular.rgb;
    float ka = p.k.x;
    float kd = p.k.y;
    float ks = p.k.z;
    float e = p.k.w;
    float rough = p.shape.x;
    vec3 direct;
    switch (model) {
    case MODEL_LAMBERT:
        direct = c * (kd * lambert(n, l));
        break;
    case MODEL_LAMBERT_WRAP:
        direct = c * (kd * lambert_wrap(n, l, p.shape.y));
        break;
    case MODEL_PHONG:
        direct = c * (kd * lambert(n, l)) + cs * (ks * phong(n, v, l, e));
        break;
    case MODEL_BLINN_PHONG:
        direct = c * (kd * lambert(n, l)) + cs * (ks * blinn_phong(n, v, l, e));
        break;
    case MODEL_PHONG_NORMALIZED:
        direct = c * (kd * lambert(n, l)) + cs * (ks * phong_normalized(n, v, l, e));
        break;
    case MODEL_BLINN_PHONG_NORMALIZED:
        direct = c * (kd * lambert(n, l)) + cs * (ks * blinn_phong_normalized(n, v, l, e));
        break;
    case MODEL_WARD:
        direct = c * (kd * lambert(n, l)) + cs * (ks * ward(n, v, l, rough));
        break;
    case MODEL_WARD_ANISOTROPIC: {
        float w = ward_anisotropic(n, v, l, t, b, p.aniso.x, p.aniso.y);
        direct = c * (kd * lambert(n, l)) + cs * (ks * w);
        break;
    }
    case MODEL_MINNAERT:
        direct = c * (kd * minnaert(n, v, l, rough));
        break;
    case MODEL_LOMMEL_SEELIGER:
        direct = c * (kd * lommel_seeliger(n, v, l));
        break;
    case MODEL_RIM:
        direct = c * (kd * lambert(n, l)) + cs * (ks * rim(n, v, p.shape.z, p.shape.w));
        break;
    case MODEL_STRAUSS:
        direct = strauss(n, v, l, c, cs, p.strauss.x, p.strauss.y, p.strauss.z);
        break;
    case MODEL_ANISOTROPIC: {
        vec2 a = anisotropic(v, l, t, e);
        direct = c * (kd * a.x) + cs * (ks * a.y);
        break;
    }
    case MODEL_OREN_NAYAR:
        direct = c * (kd * oren_nayar(n, v, l, rough));
        break;
    case MODEL_COOK_TORRANCE:
        direct = c * (kd * lambert(n, l)) + cs * ks * cook_torrance(n, v, l, rough, p.f0.rgb);
        break;
    case MODEL_ASHIKHMIN_SHIRLEY:
        direct = ashikhmin_shirley(n, v, l, t, b, c, p.f0.rgb, p.aniso.z, p.aniso.w);
        break;
    default:
        return vec3(0.0);
    }
    float att = attenuation(p.atten.w, p.atten.x, p.atten.y, p.atten.z);
    return p.ambient.rgb * ka + (p.light.rgb * att) * direct;
}

vec3 shade_model(ModelParams p, vec3 n, vec3 v, vec3 l, vec3 t, vec3 b) {
    return shade_model_id(p.model.x, p, n, v, l, t, b);
}

#endif
