// Sec. 16.4: bump mapping, GLSL twin of renderer::effects::bump.
#ifndef BUMP_GLSL
#define BUMP_GLSL

// (16.3): a normal-map texel back to a unit normal (filtering shortens it: renormalised).
vec3 decode_normal(vec3 c) {
    return normalize(2.0 * c - 1.0);
}

// A vector into the tangent space (t, b, n): (a.t, a.b, a.n).
vec3 to_tangent_space(vec3 a, vec3 t, vec3 b, vec3 n) {
    return vec3(dot(a, t), dot(a, b), dot(a, n));
}

// The book's vertex shader: unit vectors to the light and to the eye from p, in tangent space.
void tangent_light_view(vec3 p, vec3 light, vec3 eye, vec3 t, vec3 b, vec3 n,
                        out vec3 l, out vec3 v) {
    l = to_tangent_space(normalize(light - p), t, b, n);
    v = to_tangent_space(normalize(eye - p), t, b, n);
}

// The book's fragment shader: diffuse * max(n.l, 0) + max(n.h, 0)^power (white).
vec3 bump_shade(vec3 map, vec3 diffuse, vec3 l, vec3 v, float power) {
    vec3 n = decode_normal(map);
    l = normalize(l);
    v = normalize(v);
    vec3 h = normalize(l + v);
    return diffuse * max(dot(n, l), 0.0) + vec3(pow(max(dot(n, h), 0.0), power));
}

#endif
