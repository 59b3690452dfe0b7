#version 450
// Writes a VkDrawIndirectCommand and a VkDispatchIndirectCommand for the next passes.
layout(local_size_x = 1) in;
layout(set = 0, binding = 0) writeonly buffer Commands {
    uint draw[4];     // vertexCount, instanceCount, firstVertex, firstInstance
    uint dispatch[3]; // groupCountX, Y, Z
} cmds;
layout(push_constant) uniform Push {
    uint vertices;
    uint instances;
    uint groups;
} pc;

void main() {
    cmds.draw[0] = pc.vertices;
    cmds.draw[1] = pc.instances;
    cmds.draw[2] = 0u;
    cmds.draw[3] = 0u;
    cmds.dispatch[0] = pc.groups;
    cmds.dispatch[1] = 1u;
    cmds.dispatch[2] = 1u;
}
