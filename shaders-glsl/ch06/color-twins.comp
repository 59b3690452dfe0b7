#version 450
// GPU check of common/color.glsl against renderer::color (tests/tests/color_gpu.rs).
//
// Layout (std430, vec4 elements): item i owns slots [i*SLOTS, (i+1)*SLOTS) of both buffers.
// args[i*SLOTS + k] is the argument of function k; results[i*SLOTS + k] its result. Results
// are vec4(value, 1) unless noted; "ok" is 1.0 where the Rust function returns Some, else 0.0
// (the value is then 0). Hue-returning functions put rgb_hue_defined in w.
//   0 rgb_to_xyz          1 xyz_to_rgb          2 xyz_to_srgb_linear   3 srgb_linear_to_xyz
//   4 xyz_to_xyy (ok)     5 xyy_to_xyz (ok)     6 rgb_to_cmy           7 cmy_to_rgb
//   8 cmy_to_cmyk (vec4)  9 cmyk_to_cmy (arg vec4)
//  10 rgb_to_hsv (w: hue defined)   11 hsv_to_rgb (hue degrees)   12 hsv_normalized_to_rgb
//  13 rgb_to_hsl (w: hue defined)   14 hsl_to_rgb (hue degrees)
//  15 power_gamma(arg.xyz, arg.w)   16 power_gamma_inverse(arg.xyz, arg.w)
//  17 rec709_oetf  18 rec709_oetf_inverse  19 srgb_encode  20 srgb_decode   (per channel)
//  21 lightness    22 lightness_inverse                                     (per channel)
//  23 rgb_to_yuv   24 yuv_to_rgb   25 yuv_to_rgb_book
//  26..29 rgb_to_ycbcr with kinds 0..3 (601 video, 601 full, 709 video, 709 full)
//  30..33 ycbcr_to_rgb with kinds 0..3   34 ycbcr601_to_rgb_book
//  35 xyz_to_lab (D65)  36 lab_to_xyz (D65)  37 xyz_to_luv (D65, ok)  38 luv_to_xyz (D65, ok)
//  39 delta_e_ab(arg.xyz, args[slot 36].xyz) in x
#include "color.glsl"

layout(local_size_x = 64) in;

layout(set = 0, binding = 0, std430) readonly buffer Args {
    vec4 args[];
};
layout(set = 0, binding = 1, std430) writeonly buffer Results {
    vec4 results[];
};

const uint SLOTS = 40u;

vec4 ok(bool defined, vec3 v) { return vec4(v, defined ? 1.0 : 0.0); }

vec4 twin(uint k, vec4 a, uint base) {
    vec3 v = a.xyz;
    vec3 r;
    switch (k) {
    case 0u: return vec4(rgb_to_xyz(v), 1.0);
    case 1u: return vec4(xyz_to_rgb(v), 1.0);
    case 2u: return vec4(xyz_to_srgb_linear(v), 1.0);
    case 3u: return vec4(srgb_linear_to_xyz(v), 1.0);
    case 4u: { bool d = xyz_to_xyy(v, r); return ok(d, r); }
    case 5u: { bool d = xyy_to_xyz(v, r); return ok(d, r); }
    case 6u: return vec4(rgb_to_cmy(v), 1.0);
    case 7u: return vec4(cmy_to_rgb(v), 1.0);
    case 8u: return cmy_to_cmyk(v);
    case 9u: return vec4(cmyk_to_cmy(a), 1.0);
    case 10u: return ok(rgb_hue_defined(v), rgb_to_hsv(v));
    case 11u: return vec4(hsv_to_rgb(v), 1.0);
    case 12u: return vec4(hsv_normalized_to_rgb(v), 1.0);
    case 13u: return ok(rgb_hue_defined(v), rgb_to_hsl(v));
    case 14u: return vec4(hsl_to_rgb(v), 1.0);
    case 15u: return vec4(power_gamma(v, a.w), 1.0);
    case 16u: return vec4(power_gamma_inverse(v, a.w), 1.0);
    case 17u: return vec4(rec709_oetf(v), 1.0);
    case 18u: return vec4(rec709_oetf_inverse(v), 1.0);
    case 19u: return vec4(srgb_encode(v), 1.0);
    case 20u: return vec4(srgb_decode(v), 1.0);
    case 21u: return vec4(lightness(v.x), lightness(v.y), lightness(v.z), 1.0);
    case 22u: return vec4(lightness_inverse(v.x), lightness_inverse(v.y), lightness_inverse(v.z), 1.0);
    case 23u: return vec4(rgb_to_yuv(v), 1.0);
    case 24u: return vec4(yuv_to_rgb(v), 1.0);
    case 25u: return vec4(yuv_to_rgb_book(v), 1.0);
    case 26u: return vec4(rgb_to_ycbcr(v, YCBCR_BT601_VIDEO), 1.0);
    case 27u: return vec4(rgb_to_ycbcr(v, YCBCR_BT601_FULL), 1.0);
    case 28u: return vec4(rgb_to_ycbcr(v, YCBCR_BT709_VIDEO), 1.0);
    case 29u: return vec4(rgb_to_ycbcr(v, YCBCR_BT709_FULL), 1.0);
    case 30u: return vec4(ycbcr_to_rgb(v, YCBCR_BT601_VIDEO), 1.0);
    case 31u: return vec4(ycbcr_to_rgb(v, YCBCR_BT601_FULL), 1.0);
    case 32u: return vec4(ycbcr_to_rgb(v, YCBCR_BT709_VIDEO), 1.0);
    case 33u: return vec4(ycbcr_to_rgb(v, YCBCR_BT709_FULL), 1.0);
    case 34u: return vec4(ycbcr601_to_rgb_book(v), 1.0);
    case 35u: return vec4(xyz_to_lab(v), 1.0);
    case 36u: return vec4(lab_to_xyz(v), 1.0);
    case 37u: { bool d = xyz_to_luv(v, r); return ok(d, r); }
    case 38u: { bool d = luv_to_xyz(v, r); return ok(d, r); }
    case 39u: return vec4(delta_e_ab(v, args[base + 36u].xyz), 0.0, 0.0, 1.0);
    default: return vec4(0.0);
    }
}

void main() {
    uint item = gl_GlobalInvocationID.x;
    if (item >= uint(args.length()) / SLOTS) {
        return;
    }
    uint base = item * SLOTS;
    for (uint k = 0u; k < SLOTS; ++k) {
        results[base + k] = twin(k, args[base + k], base);
    }
}
