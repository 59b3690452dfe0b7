#version 450
// Sec. 16.8: the sky seen through each pixel. The pixel's world direction (inverse of the
// projection times the view's rotation) looks the Perez cube map up above the horizon; below
// it, a ground of albedo 0.25 lit by the horizon's sky colour (the book's hemicube has none).
layout(set = 0, binding = 0) uniform samplerCube sky;

layout(push_constant) uniform Push {
    mat4 clip_to_world_dir;
    vec4 extent; // xy: the output's size in pixels
} pc;

layout(location = 0) out vec4 color;

void main() {
    vec2 ndc = gl_FragCoord.xy / pc.extent.xy * 2.0 - 1.0;
    vec4 d = pc.clip_to_world_dir * vec4(ndc, 1.0, 1.0);
    vec3 dir = normalize(d.xyz / d.w);
    if (dir.z >= 0.0) {
        color = vec4(textureLod(sky, dir, 0.0).rgb, 1.0);
    } else {
        vec3 horizon = textureLod(sky, normalize(vec3(dir.xy, 0.0) + vec3(0.0, 0.0, 1e-3)), 0.0).rgb;
        color = vec4(0.25 * horizon, 1.0);
    }
}
