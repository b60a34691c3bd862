#version 450 core
// Depth-only phase: the shadow maps.
void main() {}
