// Push constants of 14.6's tessellation techniques, read by the control stage (levels) and
// the evaluation stage (mvp).
layout(push_constant) uniform Tess {
    mat4 mvp;
    vec4 outer;   // gl_TessLevelOuter[0..3]
    vec4 inner;   // gl_TessLevelInner[0..1] in xy
} tess;
