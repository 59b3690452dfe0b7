#version 450
// Sec. 16.1: the rippled mirror: the reflection rendered into `image`, mapped projectively,
// the book's 0.7 image(proj.xy / proj.w + 0.05 noise.xy) with noise at (x, y + 0.1 time, z) 3.1
// (noise recentred to [-1, 1]).
layout(set = 0, binding = 0) uniform Mirror {
    vec4 tint;   // rgb, a
    vec4 params; // x time
} mirror;
layout(set = 0, binding = 1) uniform sampler2D image;
layout(set = 0, binding = 2) uniform sampler3D noiseMap;

layout(location = 0) in vec4 proj;
layout(location = 1) in vec3 obj;
layout(location = 0) out vec4 color;

void main() {
    vec3 q = vec3(obj.x, obj.y + 0.1 * mirror.params.x, obj.z) * 3.1;
    vec2 noise = 2.0 * texture(noiseMap, q).xy - 1.0;
    color = vec4(0.7 * texture(image, proj.xy / proj.w + 0.05 * noise).rgb, 1.0);
}
