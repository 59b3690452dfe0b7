#version 450
// 17.5's kernel `animate(pos, vel, dt, n)`: one invocation a particle, positions and
// velocities as float triples (idx*3) updated in place, in the vertex buffer the draw reads.
// The book's rule: box 0.7, acc (0, -0.07, 0), damp 0.7; an axis past the box restores the
// whole OLD position (so later axes are tested at the restored position: the book's code,
// kept), flips that axis's velocity, and any reflection damps the velocity. `precise` keeps
// the compiler from fusing a*b + c, so the CPU twin (interop_step) matches bit for bit.
layout(local_size_x = 512) in; // the book's localSize
layout(set = 0, binding = 0) buffer Pos { float pos[]; };
layout(set = 0, binding = 1) buffer Vel { float vel[]; };
layout(push_constant) uniform Push { float dt; uint n; } p;

void main() {
    uint idx = gl_GlobalInvocationID.x;
    if (idx >= p.n) {
        return;
    }
    idx *= 3;
    const vec3 boxSize = vec3(0.7);
    const vec3 acc = vec3(0.0, -0.07, 0.0);
    const float damp = 0.7;
    bool refl = false;
    vec3 oldPos = vec3(pos[idx], pos[idx + 1], pos[idx + 2]);
    precise vec3 newVel = vec3(vel[idx], vel[idx + 1], vel[idx + 2]);
    precise vec3 newPos = oldPos + vec3(p.dt) * newVel;
    newVel += vec3(p.dt) * acc;
    if (abs(newPos.x) >= boxSize.x) {
        newPos = oldPos;
        newVel.x = -newVel.x;
        refl = true;
    }
    if (abs(newPos.y) >= boxSize.y) {
        newPos = oldPos;
        newVel.y = -newVel.y;
        refl = true;
    }
    if (abs(newPos.z) >= boxSize.z) {
        newPos = oldPos;
        newVel.z = -newVel.z;
        refl = true;
    }
    if (refl) {
        newVel *= damp;
    }
    pos[idx] = newPos.x;
    pos[idx + 1] = newPos.y;
    pos[idx + 2] = newPos.z;
    vel[idx] = newVel.x;
    vel[idx + 1] = newVel.y;
    vel[idx + 2] = newVel.z;
}
