// The drawing evaluation shader of 14.6's triangle patches: the outputs of common/mesh.vert
// (eye-space position, texcoord, eye-space normal) from evaluate(), for common/lit.frag.
#include "transform.glsl"

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;

void main() {
    vec3 p;
    vec3 n;
    evaluate(gl_TessCoord, p, n);
    vPosEye = (transform.mv * vec4(p, 1.0)).xyz;
    vTex = gl_TessCoord.xy;
    vNormalEye = transpose(inverse(mat3(transform.mv))) * n;
    gl_Position = transform.mvp * vec4(p, 1.0);
}
