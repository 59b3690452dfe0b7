#version 450
// The torus lit by a head light (Blinn-Phong, both sides), its contour fins in flat orange.
layout(location = 0) in vec3 gPosEye;
layout(location = 1) in vec3 gNormalEye;
layout(location = 2) flat in float gFin;
layout(location = 0) out vec4 color;

void main() {
    if (gFin > 0.5) {
        color = vec4(1.0, 0.45, 0.05, 1.0);
        return;
    }
    vec3 n = normalize(gNormalEye);
    vec3 v = normalize(-gPosEye);
    if (dot(n, v) < 0.0) n = -n;
    vec3 l = v;
    vec3 h = normalize(l + v);
    float d = max(dot(n, l), 0.0);
    float s = pow(max(dot(n, h), 0.0), 40.0);
    color = vec4(vec3(0.35, 0.45, 0.6) * (0.15 + 0.85 * d) + 0.3 * s, 1.0);
}
