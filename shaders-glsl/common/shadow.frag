#version 450
// A depth-only shadow map (kit/shadow.rs): the fragment stage writes nothing.
void main() {
}
