#version 450
// 15.1, aliasing. Top: sin(pi x) on x in [0, 12], sampled at dx = 3/2 (red dots; under the
// Nyquist rate) with the sine those samples restore, sin(2 pi fa x) with fa the alias
// frequency the host computed (-1/6: sin(-pi x / 3)), and below it sampled at dx = 1/4
// (green; above the rate) with its linear reconstruction. Bottom: a zone plate minified 6-12:1
// through a NEAREST sampler on level 0 only (left: moire) and through a trilinear
// sampler over the mip chain (right: the averaged levels are the low-pass filter).
layout(set = 0, binding = 0) uniform sampler2D plateNearest;
layout(set = 0, binding = 1) uniform sampler2D plateMipmapped;
layout(push_constant) uniform Aliasing {
    vec2 extent;
    float aliasFreq; // cycles a unit of x
    float repeats;   // zone plates across a bottom panel
} p;
layout(location = 0) out vec4 color;

const float PI = 3.14159265358979;
const float X_RANGE = 12.0;

// Coverage of a curve y = f(x) of slope s at vertical distance d, in pixels.
float curve(float d, float slope, float width) {
    return clamp(width - abs(d) / sqrt(1.0 + slope * slope), 0.0, 1.0);
}

vec3 plot(vec2 px, vec2 size, float step, bool restoreAlias, vec3 dotColor) {
    float x = px.x / size.x * X_RANGE;
    float unitsPerPx = X_RANGE / size.x;
    float yScale = size.y * 0.38; // pixels a unit of y
    float y = (size.y * 0.5 - px.y) / yScale;
    vec3 c = vec3(0.08);
    // Axis.
    c = mix(c, vec3(0.3), curve(y * yScale, 0.0, 0.7));
    // The signal.
    float f = sin(PI * x);
    float slope = PI * cos(PI * x) * yScale * unitsPerPx;
    c = mix(c, vec3(0.85), curve((f - y) * yScale, slope, 1.0));
    // The reconstruction from the samples.
    float r;
    float rslope;
    if (restoreAlias) {
        r = sin(2.0 * PI * p.aliasFreq * x);
        rslope = 2.0 * PI * p.aliasFreq * cos(2.0 * PI * p.aliasFreq * x) * yScale * unitsPerPx;
    } else {
        float i = floor(x / step);
        float a = sin(PI * i * step), b = sin(PI * (i + 1.0) * step);
        float t = (x - i * step) / step;
        r = mix(a, b, t);
        rslope = (b - a) / step * yScale * unitsPerPx;
    }
    c = mix(c, dotColor * 0.8, curve((r - y) * yScale, rslope, 1.0));
    // The samples, dots of 3 pixels.
    float k = floor(x / step + 0.5);
    vec2 s = vec2(k * step / unitsPerPx, size.y * 0.5 - sin(PI * k * step) * yScale);
    c = mix(c, dotColor, clamp(3.5 - length(px - s), 0.0, 1.0));
    return c;
}

void main() {
    vec2 px = gl_FragCoord.xy;
    float half_h = floor(p.extent.y * 0.5);
    if (px.y < half_h) {
        float rowH = floor(half_h * 0.5);
        if (px.y < rowH) {
            color = vec4(plot(px, vec2(p.extent.x, rowH), 1.5, true, vec3(1.0, 0.25, 0.2)), 1.0);
        } else {
            vec2 q = vec2(px.x, px.y - rowH);
            color = vec4(plot(q, vec2(p.extent.x, half_h - rowH), 0.25, false, vec3(0.3, 1.0, 0.35)), 1.0);
        }
        return;
    }
    float panelW = floor(p.extent.x * 0.5);
    bool right = px.x >= panelW;
    vec2 local = vec2(px.x - (right ? panelW : 0.0), px.y - half_h);
    vec2 uv = local / vec2(panelW, p.extent.y - half_h) * p.repeats;
    vec3 c = right ? texture(plateMipmapped, uv).rgb : texture(plateNearest, uv).rgb;
    // A one-pixel divider.
    if (abs(px.x - panelW) < 0.5) {
        c = vec3(0.9, 0.2, 0.2);
    }
    color = vec4(c, 1.0);
}
