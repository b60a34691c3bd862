#version 450 core
// Depth-only phase (shadow maps).
void main() {}
