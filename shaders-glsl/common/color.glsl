// Colour models of chapter 6 (sec. 6.1-6.8): GLSL twins of the Rust module renderer::color, with
// the same names, equations and constants (checked against it by tests/tests/color_gpu.rs).
//
// Conventions:
// - Inputs must be finite: GPUs give no NaN guarantees, so the Rust functions' NaN handling
//   has no twin here. Bounded models clamp their inputs to the same domains as the Rust ones.
// - Where Rust returns Option because of a singular point (xyY, L*u*v*), the twin returns
//   bool (false = None) and writes the result to an `out` parameter (zero when false).
// - Hue is in degrees [0, 360). Rust's undefined hue (grays: max == min) is returned as 0
//   here; rgb_hue_defined(rgb) tells whether it exists.
// - Matrices are written row by row as the book prints them: mat3(row0, row1, row2) stores
//   the rows as columns, so `v * M` (row vector times matrix) is the book's M*v.
#ifndef COLOR_GLSL
#define COLOR_GLSL

// ---- CIE XYZ and linear RGB (6.5), (6.6), (6.26) -------------------------------------------

const mat3 XYZ_TO_RGB709 = mat3(
    vec3(3.240479, -1.537150, -0.498535),
    vec3(-0.969256, 1.875992, 0.041556),
    vec3(0.055648, -0.204043, 1.057311));
const mat3 RGB709_TO_XYZ = mat3(
    vec3(0.412453, 0.357580, 0.180423),
    vec3(0.212671, 0.715160, 0.072169),
    vec3(0.019334, 0.119193, 0.950227));
const mat3 XYZ_TO_SRGB = mat3(
    vec3(3.2406, -1.5372, -0.4986),
    vec3(-0.9689, 1.8758, 0.0415),
    vec3(0.0557, -0.2040, 1.0570));
// Exact inverse of (6.26) (the book prints none).
const mat3 SRGB_TO_XYZ = mat3(
    vec3(0.412395589, 0.357583431, 0.180492647),
    vec3(0.212586231, 0.715170304, 0.072200499),
    vec3(0.019297215, 0.119183865, 0.950497125));
// RGB (1, 1, 1) under (6.6): the row sums.
const vec3 D65_WHITE = vec3(0.950456, 1.0, 1.088754);

vec3 rgb_to_xyz(vec3 rgb) { return rgb * RGB709_TO_XYZ; }
// Out-of-gamut colours come back outside [0, 1], unclamped.
vec3 xyz_to_rgb(vec3 xyz) { return xyz * XYZ_TO_RGB709; }
vec3 xyz_to_srgb_linear(vec3 xyz) { return xyz * XYZ_TO_SRGB; }
vec3 srgb_linear_to_xyz(vec3 rgb) { return rgb * SRGB_TO_XYZ; }

bool in_gamut(vec3 rgb, float tolerance) {
    return all(greaterThanEqual(rgb, vec3(-tolerance)))
        && all(lessThanEqual(rgb, vec3(1.0 + tolerance)));
}

// (x, y, Y); false for X + Y + Z = 0.
bool xyz_to_xyy(vec3 xyz, out vec3 xyy) {
    float sum = xyz.x + xyz.y + xyz.z;
    if (sum == 0.0) {
        xyy = vec3(0.0);
        return false;
    }
    xyy = vec3(xyz.x / sum, xyz.y / sum, xyz.y);
    return true;
}

bool xyz_to_xy(vec3 xyz, out vec2 xy) {
    vec3 xyy;
    bool ok = xyz_to_xyy(xyz, xyy);
    xy = xyy.xy;
    return ok;
}

// X = (Y/y)x, Z = (Y/y)(1 - x - y); false for y = 0.
bool xyy_to_xyz(vec3 xyy, out vec3 xyz) {
    if (xyy.y == 0.0) {
        xyz = vec3(0.0);
        return false;
    }
    float k = xyy.z / xyy.y;
    xyz = vec3(k * xyy.x, xyy.z, k * (1.0 - xyy.x - xyy.y));
    return true;
}

// ---- CMY and CMYK (sec. 6.3) -----------------------------------------------------------------

vec3 rgb_to_cmy(vec3 rgb) { return vec3(1.0) - clamp(rgb, 0.0, 1.0); }
vec3 cmy_to_rgb(vec3 cmy) { return vec3(1.0) - clamp(cmy, 0.0, 1.0); }

// The book's CMYK: k = min(c, m, y) subtracted from each ink, no division by 1 - k.
vec4 cmy_to_cmyk(vec3 cmy) {
    vec3 c = clamp(cmy, 0.0, 1.0);
    float k = min(c.x, min(c.y, c.z));
    return vec4(c - k, k);
}

vec3 cmyk_to_cmy(vec4 cmyk) {
    vec4 c = clamp(cmyk, 0.0, 1.0);
    return min(c.xyz + c.w, vec3(1.0));
}

vec4 rgb_to_cmyk(vec3 rgb) { return cmy_to_cmyk(rgb_to_cmy(rgb)); }
vec3 cmyk_to_rgb(vec4 cmyk) { return cmy_to_rgb(cmyk_to_cmy(cmyk)); }

// ---- HSV and HSL (sec. 6.4) ------------------------------------------------------------------

// False for grays (max == min after clamping), where HSV/HSL hue does not exist.
bool rgb_hue_defined(vec3 rgb) {
    vec3 c = clamp(rgb, 0.0, 1.0);
    return max(c.r, max(c.g, c.b)) > min(c.r, min(c.g, c.b));
}

// Hue in degrees [0, 360) of a clamped colour with maximum mx and chroma d > 0 (0 for d = 0).
// Ties go to the first maximum in r, g, b order.
float color_hue(vec3 c, float mx, float d) {
    if (d <= 0.0) {
        return 0.0;
    }
    float h;
    if (mx == c.r) {
        h = 60.0 * ((c.g - c.b) / d);
    } else if (mx == c.g) {
        h = 60.0 * ((c.b - c.r) / d + 2.0);
    } else {
        h = 60.0 * ((c.r - c.g) / d + 4.0); // the book's code lacks this /d (erratum)
    }
    if (h < 0.0) {
        h += 360.0; // the book has no wrap: magenta would be -60
    }
    return h >= 360.0 ? 0.0 : h;
}

// (h degrees, s, v); undefined hue -> 0 (see rgb_hue_defined).
vec3 rgb_to_hsv(vec3 rgb) {
    vec3 c = clamp(rgb, 0.0, 1.0);
    float mx = max(c.r, max(c.g, c.b));
    float d = mx - min(c.r, min(c.g, c.b));
    return vec3(color_hue(c, mx, d), d > 0.0 ? d / mx : 0.0, mx);
}

// Hexcone with the hue in sectors h6 in [0, 6]; sector 6 (a hue wrapped up to 360) is 0.
vec3 color_hexcone(float h6, float s, float v) {
    float i = floor(h6);
    float f = h6 - i;
    float p = v * (1.0 - s);
    float q = v * (1.0 - s * f);
    float t = v * (1.0 - s * (1.0 - f));
    int sector = int(i);
    if (sector == 1) return vec3(q, v, p);
    if (sector == 2) return vec3(p, v, t);
    if (sector == 3) return vec3(p, q, v);
    if (sector == 4) return vec3(t, p, v);
    if (sector == 5) return vec3(v, p, q);
    return vec3(v, t, p);
}

// Hue in degrees (any value, wrapped into [0, 360)); s, v clamped to [0, 1].
vec3 hsv_degrees_to_rgb(float h, float s, float v) {
    return color_hexcone(mod(h, 360.0) / 60.0, clamp(s, 0.0, 1.0), clamp(v, 0.0, 1.0));
}

// hsv = (h degrees, s, v).
vec3 hsv_to_rgb(vec3 hsv) { return hsv_degrees_to_rgb(hsv.x, hsv.y, hsv.z); }

// The book's hsvToRgb: hue normalised to turns [0, 1) (wrapped).
vec3 hsv_normalized_to_rgb(vec3 hsv) {
    return color_hexcone(fract(hsv.x) * 6.0, clamp(hsv.y, 0.0, 1.0), clamp(hsv.z, 0.0, 1.0));
}

// (h degrees, s, l); grays (white and black too) get s = 0 and hue 0.
vec3 rgb_to_hsl(vec3 rgb) {
    vec3 c = clamp(rgb, 0.0, 1.0);
    float mx = max(c.r, max(c.g, c.b));
    float mn = min(c.r, min(c.g, c.b));
    float d = mx - mn;
    // 1 - |2L - 1| == min(mx + mn, 2 - mx - mn), without the cancellation for dark colours.
    float s = d > 0.0 ? d / min(mx + mn, 2.0 - mx - mn) : 0.0;
    return vec3(color_hue(c, mx, d), s, 0.5 * (mx + mn));
}

float color_hsl_channel(float v1, float v2, float t) {
    // Wrap t into [0, 1]: missing in the book's code (erratum), where red gets B = -2.
    if (t < 0.0) t += 1.0;
    else if (t > 1.0) t -= 1.0;
    if (6.0 * t < 1.0) return v1 + (v2 - v1) * 6.0 * t;
    if (2.0 * t < 1.0) return v2;
    if (3.0 * t < 2.0) return v1 + (v2 - v1) * (2.0 / 3.0 - t) * 6.0;
    return v1;
}

vec3 hsl_degrees_to_rgb(float h, float s, float l) {
    s = clamp(s, 0.0, 1.0);
    l = clamp(l, 0.0, 1.0);
    float v2 = l <= 0.5 ? l * (1.0 + s) : l + s - l * s;
    float v1 = 2.0 * l - v2;
    float hn = mod(h, 360.0) / 360.0;
    return vec3(color_hsl_channel(v1, v2, hn + 1.0 / 3.0),
                color_hsl_channel(v1, v2, hn),
                color_hsl_channel(v1, v2, hn - 1.0 / 3.0));
}

// hsl = (h degrees, s, l).
vec3 hsl_to_rgb(vec3 hsl) { return hsl_degrees_to_rgb(hsl.x, hsl.y, hsl.z); }

// ---- Transfer functions (sec. 6.5, sec. 6.8); arguments clamped to [0, 1] -------------------------

// x^gamma; gamma must be positive.
float power_gamma(float x, float gamma) { return pow(clamp(x, 0.0, 1.0), gamma); }
vec3 power_gamma(vec3 x, float gamma) { return pow(clamp(x, 0.0, 1.0), vec3(gamma)); }
float power_gamma_inverse(float x, float gamma) { return pow(clamp(x, 0.0, 1.0), 1.0 / gamma); }
vec3 power_gamma_inverse(vec3 x, float gamma) {
    return pow(clamp(x, 0.0, 1.0), vec3(1.0 / gamma));
}

// Rec.709 OETF (6.16).
float rec709_oetf(float e) {
    e = clamp(e, 0.0, 1.0);
    return e <= 0.018 ? 4.5 * e : 1.099 * pow(e, 0.45) - 0.099;
}
vec3 rec709_oetf(vec3 e) {
    return vec3(rec709_oetf(e.x), rec709_oetf(e.y), rec709_oetf(e.z));
}

// Its inverse (6.17). E' in (0.081, 0.081248) is never produced by the OETF.
float rec709_oetf_inverse(float e) {
    e = clamp(e, 0.0, 1.0);
    return e <= 0.081 ? e / 4.5 : pow((e + 0.099) / 1.099, 1.0 / 0.45);
}
vec3 rec709_oetf_inverse(vec3 e) {
    return vec3(rec709_oetf_inverse(e.x), rec709_oetf_inverse(e.y), rec709_oetf_inverse(e.z));
}

// sRGB encode (6.27) with the standard's - 0.055 (the book omits it: erratum).
float srgb_encode(float x) {
    x = clamp(x, 0.0, 1.0);
    return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}
vec3 srgb_encode(vec3 x) { return vec3(srgb_encode(x.x), srgb_encode(x.y), srgb_encode(x.z)); }

// sRGB decode (6.28).
float srgb_decode(float x) {
    x = clamp(x, 0.0, 1.0);
    return x <= 0.04045 ? x / 12.92 : pow((x + 0.055) / 1.055, 2.4);
}
vec3 srgb_decode(vec3 x) { return vec3(srgb_decode(x.x), srgb_decode(x.y), srgb_decode(x.z)); }

// ---- CIE lightness, L*a*b*, L*u*v* (6.14), (6.23)-(6.25) -----------------------------------

const float LSTAR_EPSILON = 0.008856;
const float LSTAR_KAPPA = 903.3;

// L* of Y/Yn; any finite value (negative ones on the linear branch).
float lightness(float y) {
    return y > LSTAR_EPSILON ? 116.0 * pow(y, 1.0 / 3.0) - 16.0 : LSTAR_KAPPA * y;
}

float lightness_inverse(float l) {
    if (l > LSTAR_KAPPA * LSTAR_EPSILON) {
        float f = (l + 16.0) / 116.0;
        return f * f * f;
    }
    return l / LSTAR_KAPPA;
}

// CIE f with the standard linear toe below epsilon (the book's a*, b* omit it).
float color_lab_f(float t) {
    return t > LSTAR_EPSILON ? pow(t, 1.0 / 3.0) : (LSTAR_KAPPA * t + 16.0) / 116.0;
}

float color_lab_f_inverse(float u) {
    float l = 116.0 * u - 16.0;
    return l > LSTAR_KAPPA * LSTAR_EPSILON ? u * u * u : l / LSTAR_KAPPA;
}

// white: XYZ of the reference white, every component positive.
vec3 xyz_to_lab(vec3 xyz, vec3 white) {
    vec3 r = xyz / white;
    float fx = color_lab_f(r.x);
    float fy = color_lab_f(r.y);
    float fz = color_lab_f(r.z);
    return vec3(lightness(r.y), 500.0 * (fx - fy), 200.0 * (fy - fz));
}
vec3 xyz_to_lab(vec3 xyz) { return xyz_to_lab(xyz, D65_WHITE); }

vec3 lab_to_xyz(vec3 lab, vec3 white) {
    float fy = (lab.x + 16.0) / 116.0;
    return white * vec3(color_lab_f_inverse(fy + lab.y / 500.0),
                        lightness_inverse(lab.x),
                        color_lab_f_inverse(fy - lab.z / 200.0));
}
vec3 lab_to_xyz(vec3 lab) { return lab_to_xyz(lab, D65_WHITE); }

// (u', v') of (6.23); false where X + 15Y + 3Z = 0.
bool color_uv_prime(vec3 xyz, out vec2 uv) {
    float d = xyz.x + 15.0 * xyz.y + 3.0 * xyz.z;
    if (d == 0.0) {
        uv = vec2(0.0);
        return false;
    }
    uv = vec2(4.0 * xyz.x, 9.0 * xyz.y) / d;
    return true;
}

// L* = 0 gives (0, 0, 0); false where X + 15Y + 3Z = 0 with Y != 0.
bool xyz_to_luv(vec3 xyz, vec3 white, out vec3 luv) {
    luv = vec3(0.0);
    float l = lightness(xyz.y / white.y);
    if (l == 0.0) {
        return true;
    }
    vec2 uv, uvn;
    if (!color_uv_prime(xyz, uv) || !color_uv_prime(white, uvn)) {
        return false;
    }
    luv = vec3(l, 13.0 * l * (uv - uvn));
    return true;
}
bool xyz_to_luv(vec3 xyz, out vec3 luv) { return xyz_to_luv(xyz, D65_WHITE, luv); }

// L* = 0: black if u* = v* = 0, else false; false where v' = 0.
bool luv_to_xyz(vec3 luv, vec3 white, out vec3 xyz) {
    xyz = vec3(0.0);
    if (luv.x == 0.0) {
        return luv.y == 0.0 && luv.z == 0.0;
    }
    vec2 uvn;
    if (!color_uv_prime(white, uvn)) {
        return false;
    }
    vec2 uv = luv.yz / (13.0 * luv.x) + uvn;
    if (uv.y == 0.0) {
        return false;
    }
    float y = white.y * lightness_inverse(luv.x);
    float k = y / (4.0 * uv.y);
    xyz = vec3(9.0 * uv.x * k, y, (12.0 - 3.0 * uv.x - 20.0 * uv.y) * k);
    return true;
}
bool luv_to_xyz(vec3 luv, out vec3 xyz) { return luv_to_xyz(luv, D65_WHITE, xyz); }

// CIE 1976 colour difference.
float delta_e_ab(vec3 lab1, vec3 lab2) { return distance(lab1, lab2); }

// ---- Y'uv and Y'CbCr (sec. 6.6), on gamma-corrected R'G'B' -------------------------------------

const float YUV_U_MAX = 0.492 * 0.886;
const float YUV_V_MAX = 0.877 * 0.701;

// R'G'B' clamped to [0, 1].
vec3 rgb_to_yuv(vec3 rgb) {
    vec3 c = clamp(rgb, 0.0, 1.0);
    float y = dot(vec3(0.299, 0.587, 0.114), c);
    return vec3(y, 0.492 * (c.b - y), 0.877 * (c.r - y));
}

vec3 color_clamp_yuv(vec3 yuv) {
    return clamp(yuv, vec3(0.0, -YUV_U_MAX, -YUV_V_MAX), vec3(1.0, YUV_U_MAX, YUV_V_MAX));
}

// Exact inverse of (6.18); result clamped to [0, 1].
vec3 yuv_to_rgb(vec3 yuv) {
    vec3 c = color_clamp_yuv(yuv);
    float r = c.x + c.z / 0.877;
    float b = c.x + c.y / 0.492;
    float g = (c.x - 0.299 * r - 0.114 * b) / 0.587;
    return clamp(vec3(r, g, b), 0.0, 1.0);
}

// The book's printed inverse (6.19).
vec3 yuv_to_rgb_book(vec3 yuv) {
    vec3 c = color_clamp_yuv(yuv);
    return clamp(vec3(c.x + 1.140 * c.z, c.x - 0.395 * c.y - 0.581 * c.z, c.x + 2.032 * c.y),
                 0.0, 1.0);
}

// Kinds, as Rust's YCbCr enum. Video: the book's 8-bit form, R'G'B' and Y' in [16, 235],
// Cb, Cr in [16, 240] around 128. Full: R'G'B', Y' in [0, 1], Cb, Cr in [-0.5, 0.5].
const int YCBCR_BT601_VIDEO = 0;
const int YCBCR_BT601_FULL = 1;
const int YCBCR_BT709_VIDEO = 2;
const int YCBCR_BT709_FULL = 3;

// (6.20) as printed, and its exact inverse (on Y', Cb - 128, Cr - 128).
const mat3 YCBCR601_VIDEO_FWD = mat3(
    vec3(0.299, 0.587, 0.114),
    vec3(-0.172, -0.339, 0.511),
    vec3(0.511, -0.428, -0.083));
const mat3 YCBCR601_VIDEO_INV = mat3(
    vec3(1.0, -0.000287630, 1.371723146),
    vec3(1.0, -0.336531021, -0.698401831),
    vec3(1.0, 1.733593956, -0.001608297));

// Rows derived from luma weights kr, kb and chroma scale s:
// Cb = s (B' - Y') / (1 - kb), Cr = s (R' - Y') / (1 - kr).
mat3 color_ycbcr_forward(float kr, float kb, float s) {
    float kg = 1.0 - kr - kb;
    float sb = s / (1.0 - kb);
    float sr = s / (1.0 - kr);
    return mat3(vec3(kr, kg, kb), vec3(-kr * sb, -kg * sb, s), vec3(s, -kg * sr, -kb * sr));
}

mat3 color_ycbcr_inverse(float kr, float kb, float s) {
    float kg = 1.0 - kr - kb;
    float sb = s / (1.0 - kb);
    float sr = s / (1.0 - kr);
    return mat3(vec3(1.0, 0.0, 1.0 / sr),
                vec3(1.0, -kb / (kg * sb), -kr / (kg * sr)),
                vec3(1.0, 1.0 / sb, 0.0));
}

const float YCBCR_VIDEO_CHROMA = 0.5 * 224.0 / 219.0;
// BT.709: the book prints the luma weight 0.007, a misprint of 0.0722 (erratum).
const float BT709_KR = 0.2126;
const float BT709_KB = 0.0722;

bool color_ycbcr_is_video(int kind) {
    return kind == YCBCR_BT601_VIDEO || kind == YCBCR_BT709_VIDEO;
}

vec3 rgb_to_ycbcr(vec3 rgb, int kind) {
    if (kind == YCBCR_BT601_VIDEO) {
        return clamp(rgb, 16.0, 235.0) * YCBCR601_VIDEO_FWD + vec3(0.0, 128.0, 128.0);
    }
    if (kind == YCBCR_BT709_VIDEO) {
        mat3 m = color_ycbcr_forward(BT709_KR, BT709_KB, YCBCR_VIDEO_CHROMA);
        return clamp(rgb, 16.0, 235.0) * m + vec3(0.0, 128.0, 128.0);
    }
    mat3 m = kind == YCBCR_BT601_FULL ? color_ycbcr_forward(0.299, 0.114, 0.5)
                                      : color_ycbcr_forward(BT709_KR, BT709_KB, 0.5);
    return clamp(rgb, 0.0, 1.0) * m;
}

vec3 ycbcr_to_rgb(vec3 ycc, int kind) {
    if (color_ycbcr_is_video(kind)) {
        vec3 v = clamp(ycc, vec3(16.0), vec3(235.0, 240.0, 240.0)) - vec3(0.0, 128.0, 128.0);
        mat3 m = kind == YCBCR_BT601_VIDEO
            ? YCBCR601_VIDEO_INV
            : color_ycbcr_inverse(BT709_KR, BT709_KB, YCBCR_VIDEO_CHROMA);
        return clamp(v * m, 16.0, 235.0);
    }
    vec3 v = clamp(ycc, vec3(0.0, -0.5, -0.5), vec3(1.0, 0.5, 0.5));
    mat3 m = kind == YCBCR_BT601_FULL ? color_ycbcr_inverse(0.299, 0.114, 0.5)
                                      : color_ycbcr_inverse(BT709_KR, BT709_KB, 0.5);
    return clamp(v * m, 0.0, 1.0);
}

// The book's printed BT.601 inverse (6.21), video range.
vec3 ycbcr601_to_rgb_book(vec3 ycc) {
    vec3 v = clamp(ycc, vec3(16.0), vec3(235.0, 240.0, 240.0));
    float cb = v.y - 128.0;
    float cr = v.z - 128.0;
    return clamp(vec3(v.x + 1.371 * cr, v.x - 0.698 * cr - 0.336 * cb, v.x + 1.732 * cb),
                 16.0, 235.0);
}

#endif // COLOR_GLSL
