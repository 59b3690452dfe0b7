// Readers of the kit's G-buffer (kit/gbuffer.rs): the eye-space point of a pixel from its
// z_eye by the frustum ray (Fig. 16.33), and the family's Blinn-Phong point light.
// Included only; needs #version 450.
#ifndef ASHLAR_GBUFFER_KIT_GLSL
#define ASHLAR_GBUFFER_KIT_GLSL

// The specular power every surface of the family uses (kit::gbuffer::POWER).
const float GBUFFER_POWER = 40.0;

// The eye-space point at z_eye (< 0) on the ray through window position `frag` (pixels) of a
// `size` image, for a Vulkan projection (y down) with tanHalf = (aspect*tan(fovy/2),
// tan(fovy/2)): the ray's point on the z = -1 plane scaled by -z_eye (Fig. 16.33).
vec3 eyeFromZ(vec2 frag, vec2 size, float zEye, vec2 tanHalf) {
    vec2 ndc = frag / size * 2.0 - 1.0;
    vec3 ray = vec3(ndc.x * tanHalf.x, -ndc.y * tanHalf.y, -1.0);
    return ray * -zEye;
}

// A point light at eye-space `light` (intensity `color`, no falloff) on a surface at p with
// unit normal n: Lambert plus Blinn-Phong k_s * (n.h)^GBUFFER_POWER where n.l > 0.
vec3 pointLight(vec3 p, vec3 n, vec3 albedo, float ks, vec3 light, vec3 color) {
    vec3 l = normalize(light - p);
    float nl = dot(n, l);
    if (nl <= 0.0) {
        return vec3(0.0);
    }
    vec3 h = normalize(l + normalize(-p));
    return color * (albedo * nl + ks * pow(max(dot(n, h), 0.0), GBUFFER_POWER));
}

#endif
