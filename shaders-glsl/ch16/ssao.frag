#version 450
// SSAO (16.9): the book's estimator from the depth buffer (renderer::effects::ssao is the CPU
// twin). Linear depth by (16.20); N samples, each a table vector reflected about this pixel's
// random plane vector (a 4x4 tile: the book's rotateMap sampled at gl_FragCoord.xy / 4),
// offset radius * s.xy / |z| pixels; dist = max(zs - z, 0) / distScale,
// occl = 15 * max(dist * (2 - dist), 0), att += 1 / (1 + occl^2);
// result clamp(att / N + bias, 0, 1) * attScale. At half resolution (clip.z = 2) each AO texel
// estimates the full-resolution pixel at its centre.
layout(set = 0, binding = 0) uniform sampler2D depthMap;
layout(set = 0, binding = 1) uniform Ssao {
    vec4 plane[16];  // xyz unit plane vectors, index (y & 3) * 4 + (x & 3)
    vec4 table[16];  // xyz sample table
    vec4 params;     // radius (pixels), distScale, bias, attScale
    vec4 clip;       // zNear, zFar, full-resolution pixels per AO texel, sample count
} u;

layout(location = 0) out vec4 outAo;

const float OCCLUSION_GAIN = 15.0;

// (16.20): the (negative) eye z of window depth d.
float linearDepth(float d) {
    float n = u.clip.x;
    float f = u.clip.y;
    return f * n / (d * (f - n) - f);
}

void main() {
    ivec2 size = textureSize(depthMap, 0);
    vec2 frag = floor(gl_FragCoord.xy) * u.clip.z + 0.5 * u.clip.z;
    ivec2 px = min(ivec2(frag), size - 1);
    float z = linearDepth(texelFetch(depthMap, px, 0).r);
    vec3 plane = u.plane[(px.y & 3) * 4 + (px.x & 3)].xyz;
    int count = int(u.clip.w);
    float att = 0.0;
    for (int i = 0; i < count; i++) {
        vec3 s = reflect(u.table[i].xyz, plane);
        vec2 at = floor(frag + u.params.x * s.xy / abs(z));
        ivec2 q = clamp(ivec2(at), ivec2(0), size - 1);
        float zs = linearDepth(texelFetch(depthMap, q, 0).r);
        float dist = max(zs - z, 0.0) / u.params.y;
        float occl = OCCLUSION_GAIN * max(dist * (2.0 - dist), 0.0);
        att += 1.0 / (1.0 + occl * occl);
    }
    float ao = clamp(att / float(max(count, 1)) + u.params.z, 0.0, 1.0) * u.params.w;
    outAo = vec4(ao, 0.0, 0.0, 1.0);
}
