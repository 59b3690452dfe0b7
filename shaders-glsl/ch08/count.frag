#version 450
// 8.1.2: every fragment adds one (blending ONE, ONE into an R16_SFLOAT target, exact to 2048):
// with no depth test the sum is the pixel's depth complexity.
layout(location = 0) out float count;

void main() {
    count = 1.0;
}
