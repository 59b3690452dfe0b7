#version 450
// One lighting model of ch. 13, chosen by params.model (renderer::lighting::Model), evaluated
// per pixel in eye space by common/lighting.glsl (the Rust twin is renderer::lighting).
#include "lighting.glsl"

// The model is fixed for the pipeline's life, so it is a specialization constant: the driver
// compiles only its branch (params.model.x carries the same id, for the CPU twin).
layout(constant_id = 0) const int MODEL = 0;

layout(set = 0, binding = 0) uniform Shading {
    ModelParams params;
    vec4 lightEye;   // xyz: light position in eye space
} shading;

layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 3) in vec3 vTangentEye;
layout(location = 4) in vec3 vBinormalEye;
layout(location = 0) out vec4 color;

void main() {
    vec3 n = normalize(vNormalEye);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 v = normalize(-vPosEye);
    vec3 l = normalize(shading.lightEye.xyz - vPosEye);
    // Gram-Schmidt: the interpolated tangent is re-orthogonalized against the normal.
    vec3 t = normalize(vTangentEye - n * dot(n, vTangentEye));
    vec3 b = cross(n, t);
    color = vec4(shade_model_id(MODEL, shading.params, n, v, l, t, b), 1.0);
}
