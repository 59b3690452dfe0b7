#version 450
// Fills a 3D storage image: texel (x, y, z) = (x, y, z, 1) / 4, stored as RGBA8.
layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
layout(set = 0, binding = 0, rgba8) writeonly uniform image3D volume;

void main() {
    ivec3 p = ivec3(gl_GlobalInvocationID);
    imageStore(volume, p, vec4(vec3(p) / 4.0, 1.0));
}
