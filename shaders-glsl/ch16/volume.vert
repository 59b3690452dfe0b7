#version 450
// A light volume (Fig. 16.35): a sphere circumscribing light `pc.light`'s radius, in eye space.
#include "ch16/light-common.glsl"

layout(location = 0) in vec3 position;

void main() {
    Light L = lights[pc.light];
    vec3 p = L.positionRadius.xyz + position * L.positionRadius.w;
    gl_Position = pc.proj * vec4(p, 1.0);
}
