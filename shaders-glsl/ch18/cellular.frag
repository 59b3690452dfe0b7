#version 450
// 18.6 (Figs. 18.16-18.19): Worley's cellular texture over the window (the unit square tiled
// across the height), F1, F2, F3 by the exact ring search of common/cellular.glsl with the
// Euclidean, Manhattan or (18.9) metric, and the book's combinations.
layout(constant_id = 0) const int COMBO = 0;    // 0 F1, 1 F2, 2 F2-F1, 3 broken tiles (18.10),
                                                // 4 (1-F1^2)^5, 5 scale(F2-F1), 6 F1+F2-F1F2, 7 2F1F2
layout(constant_id = 1) const int METRIC = 0;   // 0 Euclidean, 1 Manhattan, 2 Minkowski

#include "ch18/tables.glsl"
#include "cellular.glsl"

layout(set = 0, binding = 2) uniform Settings {
    vec4 params;   // x: tiles across the window height, y: s (18.9), z: scale, w: bias
} settings;
layout(push_constant) uniform Push {
    vec4 time;     // x: seconds; yz: the window size
} push;

layout(location = 0) out vec4 color;

void main() {
    vec2 p = gl_FragCoord.xy / push.time.z * settings.params.x;   // the texture (period 1) tiled
    // In cell units (the feature spacing), so F1 is about 0..1 whatever the cell count.
    vec3 f = cellular(p, METRIC, settings.params.y) * float(cellPoints.cells);
    float scale = settings.params.z;
    float v;
    if (COMBO == 0) v = f.x;
    else if (COMBO == 1) v = f.y;
    else if (COMBO == 2) v = f.y - f.x;
    else if (COMBO == 3) v = clamp(scale * (f.y - f.x - settings.params.w), 0.0, 1.0);
    else if (COMBO == 4) v = pow(1.0 - f.x * f.x, 5.0);
    else if (COMBO == 5) v = scale * (f.y - f.x);
    else if (COMBO == 6) v = f.x + f.y - f.x * f.y;
    else v = 2.0 * f.x * f.y;
    color = vec4(vec3(clamp(v, 0.0, 1.0)), 1.0);
}
