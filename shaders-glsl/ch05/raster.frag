#version 450
// One constant colour per primitive (flat: no interpolation, so the stored bytes are exact).
layout(location = 0) flat in vec4 vColor;
layout(location = 0) out vec4 color;

void main() {
    color = vColor;
}
