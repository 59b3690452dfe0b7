#version 450
// The book leaves the billboards' fragment shader open: each sprite in its own primary
// (red, green, blue by primitive id), brighter towards the centre, with a dark rim marking the
// quad's edge (|uv| > 0.9) so the two triangles' extent shows.
layout(location = 0) in vec2 uv;
layout(location = 1) flat in uint id;
layout(location = 0) out vec4 color;

void main() {
    vec3 palette[3] = vec3[3](vec3(1.0, 0.1, 0.05), vec3(0.1, 1.0, 0.1), vec3(0.1, 0.2, 1.0));
    vec3 base = palette[id % 3u];
    float rim = max(abs(uv.x), abs(uv.y)) > 0.9 ? 0.45 : 1.0;
    float glow = 0.55 + 0.45 * (1.0 - min(length(uv) / 1.4142, 1.0));
    color = vec4(base * rim * glow, 1.0);
}
