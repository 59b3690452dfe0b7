#version 450
// Depth of field (16.10), the blur pass (renderer::effects::dof::gather is the CPU twin): at
// each pixel the disc radius is |a - 0.5| * radiusScale (the book's 0.02) of the image (x scaled by
// height / width so the disc is round on a non-square image); each of the 8 Poisson taps reads
// the full-resolution scene and the low map there, mixes them by its own blurriness
// b = |a_tap - 0.5|, and weighs b, or 1 where the tap is in front of the centre (the book's
// leak reduction). SHOW: 0 the image, 1 the blur factor a (grey), 2 the sharp scene, 3 the
// low map.
layout(constant_id = 0) const int SHOW = 0;
layout(set = 0, binding = 0) uniform sampler2D inputMap;
layout(set = 0, binding = 1) uniform sampler2D inputLowMap;
layout(set = 0, binding = 2) uniform Dof {
    vec4 disc;  // x: radiusScale (the book's 0.02)
} dof;

layout(location = 0) out vec4 outColor;

const vec2 POISSON[8] = vec2[8](
    vec2(0.0, 0.0),
    vec2(0.527837, -0.85868),
    vec2(-0.040088, 0.536087),
    vec2(-0.670445, -0.179949),
    vec2(-0.419418, -0.616039),
    vec2(0.440453, -0.639399),
    vec2(-0.757088, 0.349334),
    vec2(0.574619, 0.685879));

void main() {
    vec2 size = vec2(textureSize(inputMap, 0));
    vec2 tex = gl_FragCoord.xy / size;
    vec4 centre = texelFetch(inputMap, ivec2(gl_FragCoord.xy), 0);
    if (SHOW == 1) {
        outColor = vec4(vec3(centre.a), 1.0);
        return;
    }
    if (SHOW == 2) {
        outColor = vec4(centre.rgb, 1.0);
        return;
    }
    if (SHOW == 3) {
        outColor = vec4(texture(inputLowMap, tex).rgb, 1.0);
        return;
    }
    float cd = centre.a;
    float discRadius = abs(cd - 0.5) * dof.disc.x;
    vec2 aspect = vec2(size.y / size.x, 1.0);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (int i = 0; i < 8; i++) {
        vec2 at = tex + POISSON[i] * discRadius * aspect;
        vec4 high = texture(inputMap, at);
        vec4 low = texture(inputLowMap, at);
        float b = abs(high.a - 0.5);
        vec4 tap = mix(high, low, b);
        if (tap.a >= cd) {
            b = 1.0;
        }
        sum += tap.rgb * b;
        weight += b;
    }
    outColor = vec4(weight > 0.0 ? sum / weight : centre.rgb, 1.0);
}
