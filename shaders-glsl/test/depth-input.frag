#version 450
// Reads the depth attachment bound read-only in the same subpass as an input attachment and
// writes the depth it holds into red.
layout(input_attachment_index = 0, set = 0, binding = 0) uniform subpassInput depth_in;
layout(location = 0) in vec4 v_color;
layout(location = 0) out vec4 o_color;

void main() {
    o_color = vec4(subpassLoad(depth_in).r, 0.0, 0.0, 1.0);
}
