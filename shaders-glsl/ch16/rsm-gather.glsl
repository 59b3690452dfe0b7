// Reflective shadow maps (16.16): the gather of indirect light at a world point p (normal n)
// from the samples around its projection into the map (renderer::effects::rsm is the CPU
// twin). Each sample's texel is a secondary light at p_r (rebuilt from the map's depth), with
// normal n_r and flux Phi_r; it adds (16.35) Phi_r max((p - p_r).n_r, 0) max((p_r - p).n, 0) /
// |p - p_r|^4, the squared distance clamped below at one texel's area (a texel is a disc of
// that area, not a point: without the clamp the crease where two lit surfaces meet glows);
// times the sample's weight, the sum estimates the sum over every texel of the disc.
// Needs the Rsm block and the Samples buffer, and rsmDepth, rsmNormal, rsmFlux.
#ifndef ASHLAR_RSM_GATHER_GLSL
#define ASHLAR_RSM_GATHER_GLSL

vec3 gatherIndirect(vec3 p, vec3 n) {
    vec4 c = rsm.lightViewProj * vec4(p, 1.0);
    vec2 uv = c.xy / c.w * 0.5 + 0.5;
    ivec2 size = textureSize(rsmDepth, 0);
    int count = int(rsm.gather.y);
    vec3 e = vec3(0.0);
    for (int i = 0; i < count; i++) {
        vec4 s = samples[i];
        ivec2 t = ivec2(floor((uv + s.xy * rsm.gather.x) * vec2(size)));
        if (any(lessThan(t, ivec2(0))) || any(greaterThanEqual(t, size))) {
            continue;
        }
        vec4 nr = texelFetch(rsmNormal, t, 0);
        if (nr.w == 0.0) {
            continue;
        }
        vec2 tuv = (vec2(t) + 0.5) / vec2(size);
        vec4 w = rsm.invLightViewProj * vec4(tuv * 2.0 - 1.0, texelFetch(rsmDepth, t, 0).r, 1.0);
        vec3 d = p - w.xyz / w.w;
        float d2 = max(dot(d, d), rsm.check.w);
        vec3 flux = texelFetch(rsmFlux, t, 0).rgb;
        e += flux * (max(dot(d, nr.xyz), 0.0) * max(dot(-d, n), 0.0) / (d2 * d2) * s.z);
    }
    return e * rsm.gather.z;
}

#endif
