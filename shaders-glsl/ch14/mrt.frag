#version 450
// 14.4: one fragment shader, two colour outputs, each bound to its own colour attachment of
// the subpass (location i -> pColorAttachments[i], Vulkan's glDrawBuffers). Location 0: the
// surface lit by a directional eye-space light, I = base * (ka + kd * max(n.l, 0)); location 1:
// the eye-space unit normal, encoded as 0.5 n + 0.5.
layout(location = 0) in vec3 vPosEye;
layout(location = 1) in vec2 vTex;
layout(location = 2) in vec3 vNormalEye;
layout(location = 0) out vec4 shaded;
layout(location = 1) out vec4 normalOut;

const vec3 LIGHT = vec3(0.3, 0.5, 1.0);   // normalized below; see mrt::MRT_LIGHT
const vec3 BASE = vec3(0.9, 0.55, 0.1);
const float KA = 0.15;
const float KD = 0.85;

void main() {
    vec3 n = normalize(vNormalEye);
    if (!gl_FrontFacing) n = -n;
    float d = max(dot(n, normalize(LIGHT)), 0.0);
    shaded = vec4(BASE * (KA + KD * d), 1.0);
    normalOut = vec4(0.5 * n + 0.5, 1.0);
}
