// The storage buffers of ch. 18's shaders: Perlin's tables (Perlin::table_words) and the
// cellular feature points (a u32 count per side, a pad, then the points as vec2;
// Cellular::buffer_words), at set 0, bindings NOISE_TABLES_BINDING (default 0) and
// CELL_POINTS_BINDING (default 1); an includer whose bindings 0 and 1 are taken defines them.
#ifndef NOISE_TABLES_BINDING
#define NOISE_TABLES_BINDING 0
#endif
#ifndef CELL_POINTS_BINDING
#define CELL_POINTS_BINDING 1
#endif
layout(set = 0, binding = NOISE_TABLES_BINDING, std430) readonly buffer NoiseTables {
    uint perm[256];
    vec4 g2[256];
    vec4 g3[256];
    vec4 g4[256];
} noiseTables;
layout(set = 0, binding = CELL_POINTS_BINDING, std430) readonly buffer CellPoints {
    uint cells;
    vec2 points[];
} cellPoints;
