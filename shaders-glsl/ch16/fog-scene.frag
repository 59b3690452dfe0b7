#version 450
// Sec. 16.2: the scene under the fog, Lambert-lit in eye space; object 0 (the ground) is a
// checker of unit squares of its object-space xy.
layout(set = 0, binding = 0) uniform Scene {
    vec4 light;      // xyz eye-space light position
    vec4 colors[8];  // per object (gl_InstanceIndex)
} scene;

layout(location = 0) in vec3 n;
layout(location = 1) in vec3 p;
layout(location = 2) flat in int object;
layout(location = 3) in vec2 ground;
layout(location = 0) out vec4 color;

void main() {
    vec3 c = scene.colors[object].rgb;
    if (object == 0) {
        ivec2 cell = ivec2(floor(ground * 6.0));
        c *= ((cell.x + cell.y) & 1) == 0 ? 1.0 : 0.6;
    }
    vec3 l = normalize(scene.light.xyz - p);
    float d = max(dot(normalize(n), l), 0.0);
    color = vec4(c * (0.2 + 0.8 * d), 1.0);
}
