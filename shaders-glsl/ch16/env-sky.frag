#version 450
// The environment seen through each pixel: the pixel's world direction (inverse of the
// projection times the view's rotation) looks the cube map up.
layout(set = 0, binding = 0) uniform samplerCube environment;

layout(push_constant) uniform Push {
    mat4 clip_to_world_dir;
    vec4 extent; // xy: the output's size in pixels
} pc;

layout(location = 0) out vec4 color;

void main() {
    vec2 ndc = gl_FragCoord.xy / pc.extent.xy * 2.0 - 1.0;
    vec4 d = pc.clip_to_world_dir * vec4(ndc, 1.0, 1.0);
    color = vec4(texture(environment, d.xyz / d.w).rgb, 1.0);
}
