#version 450
// 9.6: position and color interleaved in one buffer (stride 6 floats), explicit locations.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 color;
layout(location = 0) out vec3 vColor;

void main() {
    vColor = color;
    gl_Position = vec4(position.x, -position.y, position.z, 1.0);
}
