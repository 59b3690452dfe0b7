#version 450
// 5.2-5.4 on the GPU: each vertex is already in NDC (the CPU put it at a virtual pixel's
// centre, x + 0.5, y + 0.5), with its primitive's colour. Vulkan's NDC has y down, like the
// virtual raster's rows, so nothing is flipped.
layout(location = 0) in vec2 position;
layout(location = 1) in vec4 color;
layout(location = 0) flat out vec4 vColor;

void main() {
    vColor = color;
    gl_Position = vec4(position, 0.0, 1.0);
    // Used by the POINT_LIST pipeline (one pixel per point); ignored for lines and triangles.
    gl_PointSize = 1.0;
}
