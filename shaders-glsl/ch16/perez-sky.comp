#version 450
// Sec. 16.8: the Perez sky (ch16/perez.glsl) into a cube map, one invocation per texel, faces
// in Vulkan layer order (common/cubemap.glsl). World z is up, as in the book.
//
// Bindings: set 0 binding 0: storage image2DArray rgba16f, writeonly, a 2D_ARRAY view of the
// cube's six layers, layout GENERAL.
// Push constants (20 bytes): vec4 sun (xyz unit direction to the sun, w turbidity T);
// uint face_size.
// Dispatch: (ceil(face_size / 8), ceil(face_size / 8), 6); workgroup 8 x 8 x 1.
#include "cubemap.glsl"
#include "ch16/perez.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

layout(set = 0, binding = 0, rgba16f) uniform writeonly image2DArray dst;

layout(push_constant) uniform Push {
    vec4 sun;
    uint face_size;
} pc;

void main() {
    uvec3 id = gl_GlobalInvocationID;
    if (id.x >= pc.face_size || id.y >= pc.face_size || id.z >= 6u) {
        return;
    }
    vec3 dir = cube_texel_dir(id.z, id.xy, pc.face_size);
    imageStore(dst, ivec3(id), vec4(perez_sky_rgb(pc.sun.w, dir, pc.sun.xyz), 1.0));
}
