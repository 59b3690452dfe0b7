#version 450
// 19.1's outlines in screen space: edge detection on the depth and normal buffers (the book
// points to the ch. 15 filters). Depth: the Sobel gradient of z_eye relative to the centre's
// |z_eye| (so the test is scale-free), an edge where it passes `depth` (silhouettes against
// the background, where z_eye = 0, always pass). Normals: an edge where some 8-neighbour's
// normal turns by more than acos(1 - `normal`) from the centre's (creases). Ink over the
// shaded colour where either holds.
layout(set = 0, binding = 0) uniform sampler2D shaded;
layout(set = 0, binding = 1) uniform sampler2D normalDepth;
layout(push_constant) uniform Push {
    vec4 thresholds;   // x: depth, y: normal, z: the line's half-width in pixels (1 or 2)
    vec4 ink;          // rgb
} push;

layout(location = 0) out vec4 color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 size = textureSize(normalDepth, 0);
    int r = int(push.thresholds.z);
    vec4 centre = texelFetch(normalDepth, p, 0);
    float z[9];
    float turn = 0.0;
    bool background = centre.w == 0.0;
    bool touchesObject = false;
    for (int j = -1; j <= 1; j++) {
        for (int i = -1; i <= 1; i++) {
            vec4 s = texelFetch(normalDepth, clamp(p + r * ivec2(i, j), ivec2(0), size - 1), 0);
            z[(j + 1) * 3 + (i + 1)] = s.w;
            if (s.w != 0.0) {
                touchesObject = true;
                if (!background) {
                    turn = max(turn, 1.0 - dot(centre.xyz, s.xyz));
                }
            }
        }
    }
    bool edge;
    if (background) {
        // Outside the object: ink where the object is within the kernel (the outer line).
        edge = touchesObject;
    } else {
        bool nearBackground = false;
        for (int k = 0; k < 9; k++) {
            nearBackground = nearBackground || z[k] == 0.0;
        }
        float gx = (z[2] + 2.0 * z[5] + z[8]) - (z[0] + 2.0 * z[3] + z[6]);
        float gy = (z[6] + 2.0 * z[7] + z[8]) - (z[0] + 2.0 * z[1] + z[2]);
        float g = length(vec2(gx, gy)) / max(abs(centre.w), 1e-6);
        edge = nearBackground || g > push.thresholds.x || turn > push.thresholds.y;
    }
    vec3 c = texelFetch(shaded, p, 0).rgb;
    color = vec4(edge ? push.ink.rgb : c, 1.0);
}
