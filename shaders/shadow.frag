#version 450
// Depth only: the rasteriser writes depth; there is no colour.
void main() {}
