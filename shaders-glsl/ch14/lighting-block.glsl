// 14.5's uniform block, as the book declares it (ERRATUM: printed "std1240"; std140 meant):
// members are used without the block's name. std140 fixes the offsets (0, 16, 32) for every
// program that declares it, so one buffer serves both pipelines of `uniform-blocks`.
layout(std140, set = 0, binding = 0) uniform Lighting {
    vec4 diffColor;
    vec4 specColor;
    float specPower;
};

// The light of both programs: a direction in eye space, towards the light.
const vec3 LIGHT_DIR = vec3(0.4, 0.6, 0.7);

// I = diffColor * max(n.l, 0) + specColor * max(n.h, 0)^specPower (Blinn-Phong), eye space.
vec3 shade(vec3 n, vec3 posEye) {
    vec3 l = normalize(LIGHT_DIR);
    vec3 v = normalize(-posEye);
    vec3 h = normalize(l + v);
    float d = max(dot(n, l), 0.0);
    float s = d > 0.0 ? pow(max(dot(n, h), 0.0), specPower) : 0.0;
    return 0.08 * diffColor.rgb + diffColor.rgb * d + specColor.rgb * s;
}
