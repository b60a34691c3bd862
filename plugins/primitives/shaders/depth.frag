#version 450 core
// Depth-only phase (shadow maps, depth pre-pass).
void main() {}
