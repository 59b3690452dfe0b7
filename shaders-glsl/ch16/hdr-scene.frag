#version 450
// Sec. 16.11: the HDR scene, into an RGBA16F target: Blinn-Phong under a light of intensity
// light.w (> 1), plus each object's emission (colors[k].w times its colour): values well above
// 1 that an 8-bit target would clip. Object 0, the ground, is a checker of its object xy.
layout(set = 0, binding = 0) uniform Scene {
    vec4 light;      // xyz eye-space light position, w intensity
    vec4 colors[8];  // per object: rgb albedo, w emission
} scene;

layout(location = 0) in vec3 n;
layout(location = 1) in vec3 p;
layout(location = 2) flat in int object;
layout(location = 3) in vec2 ground;
layout(location = 0) out vec4 color;

void main() {
    vec4 k = scene.colors[object];
    vec3 c = k.rgb;
    if (object == 0) {
        ivec2 cell = ivec2(floor(ground * 6.0));
        c *= ((cell.x + cell.y) & 1) == 0 ? 1.0 : 0.5;
    }
    vec3 nn = normalize(n);
    vec3 l = normalize(scene.light.xyz - p);
    vec3 h = normalize(l + normalize(-p));
    float I = scene.light.w;
    vec3 lit = c * (0.05 + I * max(dot(nn, l), 0.0)) + vec3(I * 0.5 * pow(max(dot(nn, h), 0.0), 60.0));
    color = vec4(lit + k.w * c, 1.0);
}
