// Sec. 16.12: the water surface's height, z = waves * sum of three octaves of the periodic 3D
// noise volume (one channel each), drifting with time; shared by the vertex shader (it moves
// the vertices) and the fragment shader (its normal, by central differences).
#ifndef WATER_GLSL
#define WATER_GLSL

float water_height(sampler3D noise, vec2 xy, float time, float waves) {
    float h = 0.0;
    h += 1.00 * (textureLod(noise, vec3(xy * 0.06 + vec2(0.010, 0.004) * time, 0.02 * time), 0.0).r - 0.5);
    h += 0.50 * (textureLod(noise, vec3(xy * 0.13 - vec2(0.006, 0.015) * time, 0.05 * time), 0.0).g - 0.5);
    h += 0.25 * (textureLod(noise, vec3(xy * 0.31 + vec2(0.020, -0.01) * time, 0.09 * time), 0.0).b - 0.5);
    return waves * 2.0 * h;
}

#endif
