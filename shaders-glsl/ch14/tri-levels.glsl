// The level of every edge and of the inside of 14.6's triangle patches (a specialization
// constant: the technique's `level` parameter), set by control-shader invocation 0.
layout(constant_id = 1) const float LEVEL = 5.0;

void setLevels() {
    if (gl_InvocationID == 0) {
        gl_TessLevelInner[0] = LEVEL;
        gl_TessLevelOuter[0] = LEVEL;
        gl_TessLevelOuter[1] = LEVEL;
        gl_TessLevelOuter[2] = LEVEL;
    }
}
