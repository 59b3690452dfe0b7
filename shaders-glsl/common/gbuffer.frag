#version 450
// The kit's G-buffer writer (kit/gbuffer.rs): target 0 (RGBA16F) the unit eye-space normal and
// z_eye (< 0 in front of the camera; the clear value 0 marks background), target 1 (RGBA8) the
// diffuse colour and k_s. A material with checker > 0 alternates its two colours on cells of
// that size in object-space x/z.
layout(set = 0, binding = 0) uniform Materials {
    vec4 albedo[8];   // rgb, k_s
    vec4 second[8];   // rgb: the checker's other colour; w: cell size (0 = plain)
} materials;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec3 vNormalEye;
layout(location = 2) in vec3 vObject;
layout(location = 3) flat in uint vMaterial;

layout(location = 0) out vec4 outNormalDepth;
layout(location = 1) out vec4 outAlbedo;

void main() {
    uint m = min(vMaterial, 7u);
    vec4 a = materials.albedo[m];
    vec4 b = materials.second[m];
    vec3 c = a.rgb;
    if (b.w > 0.0) {
        ivec2 cell = ivec2(floor(vObject.xz / b.w));
        if (((cell.x + cell.y) & 1) != 0) {
            c = b.rgb;
        }
    }
    vec3 n = normalize(vNormalEye);
    // Two-sided: the normal faces the eye (the walls are seen from inside the room).
    if (dot(n, -vPosEye) < 0.0) {
        n = -n;
    }
    outNormalDepth = vec4(n, vPosEye.z);
    outAlbedo = vec4(c, a.w);
}
