#version 450
// The periodic noise volume of 18.5's shaders: texel (i, j, k) of a size^3 RGBA16F 3D image
// holds N = 0.5 + 0.5 * noise4cTiled(texel centre * period / size, period): the book's "noise
// texture of values in [0, 1] centred at 0.5", four decorrelated components, tiling with the
// texture's REPEAT addressing.
layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;

#include "ch18/tables.glsl"
#include "noise.glsl"

layout(set = 0, binding = 2, rgba16f) uniform writeonly image3D volume;
layout(push_constant) uniform Push {
    ivec4 dims;   // x: size, y: period (lattice cells across the volume)
} push;

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    int size = push.dims.x;
    if (any(greaterThanEqual(t, ivec3(size)))) {
        return;
    }
    vec3 p = (vec3(t) + 0.5) * float(push.dims.y) / float(size);
    imageStore(volume, t, 0.5 + 0.5 * noise4cTiled(p, push.dims.y));
}
