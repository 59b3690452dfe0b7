// 14.3's particle rule (Fig. 14.14), shared by the transform-feedback vertex shader and the
// compute twin: newPos = pos + dt vel, newVel = vel + acc dt with acc = (0, -0.02, 0); then per
// axis, in the order x, y, z, where |newPos.c| >= boxSize.c: newPos -= dt vel, newVel.c
// negated; after any reflection newVel *= 0.9. The book tests each axis against newPos as the
// previous axes left it, so once x has undone the move, y and z are tested at the old position
// (and a position already outside on two axes is moved back twice: the quirk). CORNER_FIX:
// every axis is tested at the tentative position, each offending one reflected, and the move
// undone once. `precise` keeps the driver from fusing the multiply-adds, so the CPU's IEEE
// arithmetic gives the same bits.
const vec3 ACC = vec3(0.0, -0.02, 0.0);
const float DAMP = 0.9;

void particleStep(vec3 pos, vec3 vel, float dt, vec3 box, bool cornerFix,
                  out vec3 newPos, out vec3 newVel) {
    precise vec3 step = dt * vel;
    precise vec3 np = pos + step;
    precise vec3 nv = vel + ACC * dt;
    vec3 tentative = np;
    bool refl = false;
    for (int c = 0; c < 3; c++) {
        float tested = cornerFix ? tentative[c] : np[c];
        if (abs(tested) >= box[c]) {
            if (!cornerFix || !refl) {
                np = np - step;
            }
            nv[c] = -nv[c];
            refl = true;
        }
    }
    if (refl) {
        nv = nv * DAMP;
    }
    newPos = np;
    newVel = nv;
}
