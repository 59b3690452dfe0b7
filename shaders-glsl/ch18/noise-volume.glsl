// N(t), the periodic four-component noise volume of 18.5's shaders (values in [0, 1] centred
// at 0.5), sampled from the volume the compute pass generated (SOURCE 0, trilinear) or computed
// from the tables (SOURCE 1, exact). The includer declares SOURCE, `noiseVolume`, the tables
// (ch18/tables.glsl + noise.glsl) and NOISE_PERIOD (an int expression: the volume's period).
vec4 N(vec3 t) {
    if (SOURCE == 0) {
        return textureLod(noiseVolume, t, 0.0);
    }
    return 0.5 + 0.5 * noise4cTiled(t * float(NOISE_PERIOD), NOISE_PERIOD);
}

// The shaders' turbulence: 2|N(t) - 0.5| + |N(2t) - 0.5| + 0.5|N(4t) - 0.5|.
vec4 turbulence(vec3 t) {
    return 2.0 * abs(N(t) - 0.5) + abs(N(2.0 * t) - 0.5) + 0.5 * abs(N(4.0 * t) - 0.5);
}

// (18.3) over N: sum of 2^-i * 2(N(2^i t) - 0.5), `octaves` terms (signed, |.| <= 2).
vec4 fbmN(vec3 t, int octaves) {
    vec4 sum = vec4(0.0);
    float f = 1.0;
    for (int i = 0; i < octaves; i++) {
        sum += 2.0 * (N(f * t) - 0.5) / f;
        f *= 2.0;
    }
    return sum;
}
