#version 450
// Two vertex streams (needs geometryStreams): stream 0 goes to the rasterizer, stream 1 is
// captured by transform feedback (buffer 0) at twice the input position.
layout(points) in;
layout(points, max_vertices = 2) out;
layout(location = 0, stream = 1, xfb_buffer = 0, xfb_offset = 0, xfb_stride = 16) out vec4 doubled;

void main() {
    gl_Position = gl_in[0].gl_Position;
    EmitStreamVertex(0);
    EndStreamPrimitive(0);
    doubled = 2.0 * gl_in[0].gl_Position;
    EmitStreamVertex(1);
    EndStreamPrimitive(1);
}
