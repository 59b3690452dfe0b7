#version 450
// Left half: the GPU's raster of the primitives; right half: ashlar's CPU algorithms (5.2
// Bresenham lines, 5.3 midpoint circle, 5.4 top-left triangles). Each G x G raster is magnified
// to whole output pixels per virtual pixel; a virtual pixel where the two rasters differ is
// magenta on the side that lit it and dark magenta on the side that did not.
layout(set = 0, binding = 0) uniform sampler2D gpuRaster;
layout(set = 0, binding = 1) uniform sampler2D cpuRaster;
layout(push_constant) uniform Compose {
    vec4 extent; // x, y: output size in pixels
} pc;
layout(location = 0) out vec4 color;

const vec3 BACKGROUND = vec3(0.02, 0.02, 0.05);
const vec3 UNLIT = vec3(0.0);
const vec3 GRID = vec3(0.3);
const vec3 DIFFER_LIT = vec3(1.0, 0.0, 1.0);
const vec3 DIFFER_UNLIT = vec3(0.3, 0.0, 0.3);

void main() {
    vec2 size = pc.extent.xy;
    float halfWidth = floor(size.x * 0.5);
    bool right = gl_FragCoord.x >= halfWidth;
    vec2 local = vec2(gl_FragCoord.x - (right ? halfWidth : 0.0), gl_FragCoord.y);
    vec2 area = vec2(right ? size.x - halfWidth : halfWidth, size.y);
    int g = textureSize(gpuRaster, 0).x;
    // 90% of the half's shorter side, whole output pixels per virtual pixel where possible.
    float cell = min(area.x, area.y) * 0.9 / float(g);
    if (cell >= 1.0) {
        cell = floor(cell);
    }
    vec2 origin = floor((area - cell * float(g)) * 0.5);
    vec2 q = (local - origin) / cell;
    if (any(lessThan(q, vec2(0.0))) || any(greaterThanEqual(q, vec2(float(g))))) {
        color = vec4(BACKGROUND, 1.0);
        return;
    }
    ivec2 texel = clamp(ivec2(floor(q)), ivec2(0), ivec2(g - 1));
    // texelFetch: exact texels, no filtering (the sampler is NEAREST anyway).
    vec4 gpu = texelFetch(gpuRaster, texel, 0);
    vec4 cpu = texelFetch(cpuRaster, texel, 0);
    vec4 mine = right ? cpu : gpu;
    bool lit = mine.a > 0.5;
    bool differ = any(greaterThan(abs(gpu - cpu), vec4(0.5 / 255.0)));
    vec3 c = lit ? mine.rgb : UNLIT;
    if (differ) {
        c = lit ? DIFFER_LIT : DIFFER_UNLIT;
    }
    // A one-pixel grid line at the top and left of every virtual pixel, when cells are big.
    vec2 inCell = local - origin - vec2(texel) * cell;
    if (cell >= 4.0 && any(lessThan(inCell, vec2(1.0)))) {
        c = mix(c, GRID, 0.5);
    }
    color = vec4(c, 1.0);
}
