#version 450 core
// Depth-only phase (shadow maps, depth pre-pass): the vertex stage's displacement is all.
void main() {}
