#version 450
// Sec. 16.2: layered fog. Each fragment of the fog polygon is where its ray enters the fog
// (A, eye space); the scene point B on the same ray has the eye depth of the depth buffer's
// copy at this pixel, linearised by (16.20). (16.1) gives the distance through the fog (with
// the absolute value the book drops), the law (LAW, constant_id 0: 0 the book's linear
// distance * density, 1 exp) its opacity, blended over the scene. SHOW (constant_id 1): 1
// writes (distance, alpha, B_z, 1) unblended, for the check against a CPU ray-slab clip.
#include "ch16/fog.glsl"

layout(constant_id = 0) const int LAW = 0;
layout(constant_id = 1) const int SHOW = 0;

layout(set = 0, binding = 0) uniform Fog {
    vec4 color;  // rgb fog colour
    vec4 params; // x density, y near, z far
} fog;
layout(set = 0, binding = 1) uniform sampler2D depthMap;

layout(location = 0) in vec3 a;
layout(location = 0) out vec4 color;

void main() {
    float d = texelFetch(depthMap, ivec2(gl_FragCoord.xy), 0).r;
    float bz = fog_eye_z(d, fog.params.y, fog.params.z);
    float dist = fog_distance(a, bz);
    float alpha = fog_alpha(LAW, dist, fog.params.x);
    color = SHOW == 1 ? vec4(dist, alpha, bz, 1.0) : vec4(fog.color.rgb, alpha);
}
