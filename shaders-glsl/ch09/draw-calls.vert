#version 450
// draw-calls (9.2): one small box per object, its place and colour fetched the way the mode
// gives them. The source is a specialization constant, so each mode's pipeline compiles only
// its own fetch (a uniform branch would be a per-draw recompile on lavapipe).
layout(constant_id = 0) const int SOURCE = 0; // 0 push constants, 1 dynamic uniform, 2 storage

struct Object {
    vec4 place; // xy: centre (x right, y up, -1..1), zw: scale of the unit box in x and y
    vec4 color;
};

layout(push_constant) uniform Push { Object o; } push;
layout(set = 0, binding = 0) uniform Dynamic { Object o; } dyn;
layout(std430, set = 0, binding = 1) readonly buffer Objects { Object o[]; } objects;

layout(location = 0) in vec3 position; // unit box, -0.5..0.5
layout(location = 2) in vec3 normal;

layout(location = 0) flat out vec4 vColor;
layout(location = 1) out vec3 vNormal;

// A fixed tilt so that three faces of every box face the viewer.
const mat3 TILT = mat3(0.7071, 0.4082, -0.5774,
                       0.0, 0.8165, 0.5774,
                       0.7071, -0.4082, 0.5774);

void main() {
    Object o;
    if (SOURCE == 0) {
        o = push.o;
    } else if (SOURCE == 1) {
        o = dyn.o;
    } else {
        o = objects.o[gl_InstanceIndex];
    }
    vec3 p = TILT * position;
    vNormal = TILT * normal;
    vColor = o.color;
    // Orthographic, y up and z towards the viewer as in the book's eye space; Vulkan's clip
    // space has y down (negated) and depth 0..1 into the screen (nearer is smaller).
    vec2 xy = o.place.xy + o.place.zw * p.xy;
    gl_Position = vec4(xy.x, -xy.y, 0.5 - 0.4 * p.z, 1.0);
}
