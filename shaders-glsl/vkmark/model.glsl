// vkmark's model scenes: the per-frame matrices (vkmark keeps them in a uniform buffer per
// swapchain image; here they are push constants) and the static material. The model-view is
// rigid (a translation times rotations), so mat3(mv) * n equals vkmark's
// vec3(inverseTranspose(mv) * vec4(n, 1)).
layout(push_constant) uniform Frame {
    mat4 mvp;
    mat4 mv;
} frame;

layout(set = 0, binding = 0) uniform Material {
    vec4 diffuse;
} material;
