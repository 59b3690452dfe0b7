#version 450
// Layered rendering: the triangle is emitted once into each of three layers, in that layer's
// color (red, green, blue).
layout(triangles) in;
layout(triangle_strip, max_vertices = 9) out;
layout(location = 0) in vec4 v_color[];
layout(location = 0) out vec4 g_color;

void main() {
    for (int layer = 0; layer < 3; layer++) {
        for (int i = 0; i < 3; i++) {
            gl_Layer = layer;
            gl_Position = gl_in[i].gl_Position;
            g_color = vec4(layer == 0 ? 1.0 : 0.0, layer == 1 ? 1.0 : 0.0, layer == 2 ? 1.0 : 0.0, 1.0);
            EmitVertex();
        }
        EndPrimitive();
    }
}
