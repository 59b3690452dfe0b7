#version 450
// Sec. 16.3: a textured particle. Discarded where the sprite's red is below 0.02, as the
// book's. SOFT (constant_id 0) 1: the book's soft particle, d1 the scene's linear depth from
// the depth buffer's copy (16.20), d2 the fragment's, d = min(0.5, |d1 - d2| 0.3), alpha *= d c.r
// (so a soft particle is at most half as opaque as a hard one, as printed); 0: hard,
// alpha = c.r, cut by the scene's depth test.
#include "ch16/fog.glsl"

layout(constant_id = 0) const int SOFT = 1;

layout(set = 0, binding = 0) uniform sampler2D particleMap;
layout(set = 0, binding = 1) uniform sampler2D depthMap;
layout(set = 0, binding = 2) uniform Planes {
    vec4 planes; // x near, y far
} planes;

layout(location = 0) in vec2 tex;
layout(location = 1) in vec4 color;
layout(location = 2) in float eyeZ;
layout(location = 0) out vec4 outColor;

void main() {
    vec4 c = texture(particleMap, tex);
    if (c.r < 0.02) {
        discard;
    }
    float alpha = color.a;
    if (SOFT == 1) {
        float d1 = fog_eye_z(texelFetch(depthMap, ivec2(gl_FragCoord.xy), 0).r, planes.planes.x, planes.planes.y);
        float d = min(0.5, abs(d1 - eyeZ) * 0.3);
        alpha *= d * c.r;
    } else {
        alpha *= c.r;
    }
    outColor = vec4(color.rgb * (0.6 + 0.4 * c.g), alpha);
}
