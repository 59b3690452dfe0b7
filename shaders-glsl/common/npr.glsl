// The non-photorealistic models of ch. 19: GLSL twins of renderer::lighting::npr (checked
// against them by a compute test).

// 19.1: max(n.l, 0) quantised to 0.2, 0.5, 0.8, 1 (strict < tests, as the book's).
float toonDiffuse(float d) {
    d = max(d, 0.0);
    if (d < 0.2) return 0.2;
    if (d < 0.5) return 0.5;
    if (d < 0.8) return 0.8;
    return 1.0;
}

// 19.1: max(n.h, 0)^50 quantised to 0 or 1.
float toonSpecular(float s) {
    return s < 0.5 ? 0.0 : 1.0;
}

// (19.1)-(19.2) as the book prints them: the cool colour weighted by (1 + n.l)/2. warmToLight
// swaps the weights (Gooch et al. 1998).
vec3 gooch(float nl, float nh, vec3 c, float alpha, float beta, float p, bool warmToLight) {
    vec3 cool = c + alpha * vec3(0.0, 0.0, 1.0);
    vec3 warm = c + beta * vec3(1.0, 1.0, 0.0);
    float t = warmToLight ? -nl : nl;
    return 0.5 * (1.0 + t) * cool + 0.5 * (1.0 - t) * warm + vec3(pow(max(nh, 0.0), p));
}

// 19.4's layer thicknesses (19.3)-(19.4) with the book's constants (ambient 0.4, diffuse
// (0, 0, 1), exponent 50); soft scales the diffuse layer by max(n.v, 0).
void watercolorLayers(float nl, float nh, float nv, bool soft, out vec3 diffuseT, out vec3 unlitT) {
    float spec = pow(max(nh, 0.0), 50.0);
    diffuseT = (1.0 - spec) * (vec3(1.0) - vec3(0.0, 0.0, 1.0));
    if (soft) {
        diffuseT *= max(nv, 0.0);
    }
    unlitT = (1.0 - max(nl, 0.0)) * (vec3(1.0) - vec3(0.4));
}

// (19.5): 1 - diffuse * unlit * noise.
vec3 watercolor(float nl, float nh, float nv, float noiseValue, bool soft) {
    vec3 d, u;
    watercolorLayers(nl, nh, nv, soft, d, u);
    return vec3(1.0) - d * u * noiseValue;
}
