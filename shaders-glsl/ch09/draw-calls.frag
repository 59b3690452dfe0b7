#version 450
// draw-calls (9.2): flat colour with a fixed directional light, or (SHADE = 1) the object's
// colour alone, which identifies the object in the image.
layout(constant_id = 1) const int SHADE = 0;

layout(location = 0) flat in vec4 vColor;
layout(location = 1) in vec3 vNormal;
layout(location = 0) out vec4 outColor;

void main() {
    if (SHADE == 1) {
        outColor = vColor;
        return;
    }
    // Light from the upper left, on the viewer's side (y up, z towards the viewer).
    float d = max(dot(normalize(vNormal), normalize(vec3(-0.4, 0.6, 0.7))), 0.0);
    outColor = vec4(vColor.rgb * (0.35 + 0.65 * d), 1.0);
}
