// Sec. 16.7: parallax (16.10), offset limiting (16.11), steep parallax, POM and cone step
// mapping in tangent space, GLSL twin of renderer::effects::parallax. Heights H in [0, 1]
// (1 = top), `scale` the relief depth in texture units, v the unit vector to the eye. The
// height field is sampled bilinearly between texel centres with texelFetch and wrapping, so
// the CPU reference computes the same values on any driver.
#ifndef PARALLAX_GLSL
#define PARALLAX_GLSL

float height_fetch(sampler2D map, ivec2 p) {
    ivec2 size = textureSize(map, 0);
    ivec2 q = ((p % size) + size) % size;
    return texelFetch(map, q, 0).r;
}

float height_at(sampler2D map, vec2 uv) {
    vec2 p = uv * vec2(textureSize(map, 0)) - 0.5;
    vec2 f = floor(p);
    vec2 t = p - f;
    ivec2 i = ivec2(f);
    float a = mix(height_fetch(map, i), height_fetch(map, i + ivec2(1, 0)), t.x);
    float b = mix(height_fetch(map, i + ivec2(0, 1)), height_fetch(map, i + ivec2(1, 1)), t.x);
    return mix(a, b, t.y);
}

float cone_at(sampler2D cones, vec2 uv) {
    return height_fetch(cones, ivec2(floor(uv * vec2(textureSize(cones, 0)))));
}

// Each method returns (u, v, height reached).
vec3 parallax_basic(sampler2D map, vec2 tex, vec3 v, float scale, float bias) {
    float h = scale * (1.0 - height_at(map, tex)) + bias;
    vec2 uv = tex - v.xy * (h / v.z);
    return vec3(uv, height_at(map, uv));
}

vec3 parallax_offset_limited(sampler2D map, vec2 tex, vec3 v, float scale, float bias) {
    float h = scale * (1.0 - height_at(map, tex)) + bias;
    vec2 uv = tex - v.xy * h;
    return vec3(uv, height_at(map, uv));
}

// Steep parallax and POM: layers of 1/steps from height 1 down; `pom` adds the linear
// intersection of the last segment.
vec3 parallax_layers(sampler2D map, vec2 tex, vec3 v, float scale, int steps, bool pom) {
    float step = 1.0 / float(steps);
    vec2 dtex = v.xy * (scale * step / v.z);
    float height = 1.0;
    vec2 tx = tex;
    float h = height_at(map, tx);
    for (int i = 0; i < steps; i++) {
        if (h >= height) {
            break;
        }
        height -= step;
        tx -= dtex;
        h = height_at(map, tx);
    }
    if (!pom || height >= 1.0) {
        return vec3(tx, height);
    }
    vec2 prev = tx + dtex;
    float h_prev = height_at(map, prev) - (height + step);
    float h_cur = h - height;
    float denom = h_cur - h_prev;
    float w = denom != 0.0 ? h_cur / denom : 0.0;
    return vec3(mix(tx, prev, w), height + w * step);
}

// Cone step mapping: dz = c (D - z) / (|duv/dz| + c) towards the cone of the texel below.
vec3 parallax_cone_step(sampler2D map, sampler2D cones, vec2 tex, vec3 v, float scale, int steps) {
    vec2 ds = -v.xy * (scale / v.z);
    float len = length(ds);
    float z = 0.0;
    for (int i = 0; i < steps; i++) {
        vec2 uv = tex + ds * z;
        float d = 1.0 - height_at(map, uv) - z;
        if (d <= 0.0) {
            break;
        }
        float c = cone_at(cones, uv);
        z += c * d / (len + c);
    }
    return vec3(tex + ds * z, 1.0 - z);
}

// method: 0 parallax, 1 offset-limited, 2 steep, 3 pom, 4 cone-step.
vec3 parallax_method(int method, sampler2D map, sampler2D cones, vec2 tex, vec3 v,
                     float scale, float bias, int steps) {
    switch (method) {
    case 0: return parallax_basic(map, tex, v, scale, bias);
    case 1: return parallax_offset_limited(map, tex, v, scale, bias);
    case 2: return parallax_layers(map, tex, v, scale, steps, false);
    case 3: return parallax_layers(map, tex, v, scale, steps, true);
    default: return parallax_cone_step(map, cones, tex, v, scale, steps);
    }
}

#endif
