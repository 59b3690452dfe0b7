// Deferred shading (16.13): GLSL twins of the Rust module renderer::lighting::deferred, with
// the same parameter order and f32 operations in the same order, so that
// DEFERRED_AMBIENT * albedo + sum over lights of shadeLight(...) matches deferred::shade to
// float rounding (the GPU-vs-CPU check compares to 1e-3).
//
// Conventions: eye space, right-handed, the camera looks down -z (zEye < 0 in front of it);
// normals are unit; depth is Vulkan window depth 0..1 from the project's vulkan::perspective.
// Included only (common/ is not compiled standalone); needs #version 450.
#ifndef ASHLAR_DEFERRED_GLSL
#define ASHLAR_DEFERRED_GLSL

// Ambient weight: the image is DEFERRED_AMBIENT * albedo where no light reaches. Added once
// per pixel, never per light.
const float DEFERRED_AMBIENT = 0.05;
// The book's gloss ks and specular power of G-buffer C (Fig. 16.34).
const float DEFERRED_KS = 0.7;
const float DEFERRED_POWER = 70.0;

// One point light (std430 and std140: two vec4, 32 bytes, no padding); twin of GpuLight.
struct Light {
    vec4 positionRadius; // xyz = EYE-space position, w = radius (contribution 0 at and beyond)
    vec4 color;          // rgb = colour times intensity, w unused
};

// ---- normal encoding (Fig. 16.34) ------------------------------------------------------------

// (nx, ny) for nz >= 0; (nx + 3, ny) for nz < 0, moving x from [-1, 1] into [2, 4].
vec2 encodeNormal(vec3 n) {
    if (n.z < 0.0) {
        return vec2(n.x + 3.0, n.y);
    }
    return vec2(n.x, n.y);
}

// x > 1.5 means nz < 0; nz = +-sqrt(1 - nx^2 - ny^2), the radicand clamped at 0 so storage
// rounding cannot give NaN.
vec3 decodeNormal(vec2 e) {
    if (e.x > 1.5) {
        float nx = e.x - 3.0;
        float nz = -sqrt(max(1.0 - nx * nx - e.y * e.y, 0.0));
        return vec3(nx, e.y, nz);
    }
    return vec3(e.x, e.y, sqrt(max(1.0 - e.x * e.x - e.y * e.y, 0.0)));
}

// ---- depth <-> zEye (16.27)-(16.31) ----------------------------------------------------------

// ERRATUM (16.30): the printed formula is garbled; used the corrected
// d = (far + far*near/zEye)/(far - near), 0 at zEye = -near, 1 at zEye = -far. It holds for
// Vulkan's 0..1 depth with vulkan::perspective (third row 0, 0, f/(n-f), nf/(n-f); w = -zEye).
float depthFromZEye(float zEye, float near, float far) {
    return (far + far * near / zEye) / (far - near);
}

// (16.31): zEye = far*near/(d*(far - near) - far). A depth error dd gives a relative zEye
// error of about dd*|zEye|/near.
float zEyeFromDepth(float d, float near, float far) {
    return far * near / (d * (far - near) - far);
}

// Eye-space point at depth zEye on the frustum ray through any eye-space point `ray` of the
// pixel (ray.z != 0), e.g. the interpolated position on the z = -1 plane (Fig. 16.33).
vec3 positionFromRay(vec3 ray, float zEye) {
    return ray * (zEye / ray.z);
}

// ---- shading ---------------------------------------------------------------------------------

// s normalised, or 0 for a (near-)zero vector.
vec3 deferredSafeNormalize(vec3 s) {
    float d = dot(s, s);
    if (d > 1e-12) {
        return s * (1.0 / sqrt(d));
    }
    return vec3(0.0);
}

// One light's contribution at eye-space point p with unit normal n (no ambient):
// color * att * (max(n.l, 0) * albedo + ks * spec), att = clamp(1 - (d/r)^2, 0, 1)^2,
// l = normalize(light - p), v = normalize(-p), h = normalize(l + v),
// spec = max(n.h, 0)^power where n.l > 0, else 0.
// The windowed falloff is exactly 0 at the light volume's sphere (d = r), so a full-screen pass
// and light volumes give the same image. Not the book's max(0.2, l.n): that per-light floor is
// an ambient term that only makes sense with one light; summed over many lights it washes the
// image out and makes light volumes (which skip pixels outside a light) differ from a
// full-screen pass. Degenerate inputs (r <= 0, light at p, p at the eye) stay finite.
vec3 shadeLight(vec3 p, vec3 n, vec3 albedo, float ks, float power, Light L) {
    vec3 toLight = L.positionRadius.xyz - p;
    float r = L.positionRadius.w;
    float d = length(toLight);
    if (r <= 0.0 || d <= 0.0) {
        return vec3(0.0);
    }
    float x = d / r;
    float w = clamp(1.0 - x * x, 0.0, 1.0);
    float att = w * w;
    vec3 l = toLight * (1.0 / d);
    float nl = dot(n, l);
    if (att <= 0.0 || nl <= 0.0) {
        return vec3(0.0);
    }
    vec3 v = deferredSafeNormalize(-p);
    vec3 h = deferredSafeNormalize(l + v);
    float nh = max(dot(n, h), 0.0);
    float spec = 0.0;
    if (nh > 0.0) {
        spec = pow(nh, power);
    }
    return L.color.rgb * att * (albedo * nl + vec3(ks * spec));
}

#endif
