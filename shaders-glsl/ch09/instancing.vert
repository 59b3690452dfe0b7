#version 450
// 9.11: one mesh drawn 100 times; each instance's place comes from gl_InstanceIndex alone,
// offs = (id mod 10 - 5, id div 10 - 5, 0), position = mv (0.3 pos + 5 offs) as printed. The same
// shader serves one instanced draw and 100 single-instance draws (firstInstance = id).
#include "transform.glsl"

layout(location = 0) in vec3 position;
layout(location = 1) in vec2 texcoord;
layout(location = 2) in vec3 normal;

layout(location = 0) out vec3 vPosEye;
layout(location = 1) out vec2 vTex;
layout(location = 2) out vec3 vNormalEye;

void main() {
    int id = gl_InstanceIndex;
    vec3 offs = vec3(float(id % 10 - 5), float(id / 10 - 5), 0.0);
    vec4 p = vec4(0.3 * position + 5.0 * offs, 1.0);
    vec4 e = transform.mv * p;
    vPosEye = e.xyz;
    vTex = texcoord;
    // The instance transform is a uniform scale and a shift: mv's normal matrix still applies.
    vNormalEye = transpose(inverse(mat3(transform.mv))) * normal;
    gl_Position = transform.mvp * p;
}
