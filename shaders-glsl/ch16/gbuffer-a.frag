#version 450
// G-buffer A (Fig. 16.31): eye-space position and normal, two RGBA16F targets.
#include "ch16/gbuffer.glsl"
layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec4 outNormal;
void main() {
    outPosition = vec4(vPosEye, 1.0);
    outNormal = vec4(normalize(vNormalEye), 1.0);
}
