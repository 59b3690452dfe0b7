// 14.6's simple evaluation shader body: the generated point is the barycentric combination
// (gl_TessCoord = (u, v, w)) of the patch's 3 vertices. The spacing is an execution mode of
// the module (a layout qualifier), so each spacing is its own small file including this.
#include "tess.glsl"

void main() {
    vec3 c = gl_TessCoord;
    vec4 p = c.x * gl_in[0].gl_Position + c.y * gl_in[1].gl_Position + c.z * gl_in[2].gl_Position;
    gl_Position = tess.mvp * p;
}
