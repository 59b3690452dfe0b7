// The storage buffers of ch. 18's shaders at set 0, bindings 0 and 1: Perlin's tables
// (Perlin::table_words) and the cellular feature points (a u32 count per side, then the
// points as vec2; Cellular::buffer_words).
layout(set = 0, binding = 0, std430) readonly buffer NoiseTables {
    uint perm[256];
    vec4 g2[256];
    vec4 g3[256];
    vec4 g4[256];
} noiseTables;
layout(set = 0, binding = 1, std430) readonly buffer CellPoints {
    uint cells;
    vec2 points[];
} cellPoints;
