#version 450
// Dispatched indirectly: invocation i writes i + 1.
layout(local_size_x = 8) in;
layout(set = 0, binding = 0) writeonly buffer Out {
    uint values[];
} o;

void main() {
    uint i = gl_GlobalInvocationID.x;
    o.values[i] = i + 1u;
}
