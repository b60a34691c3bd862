#version 450 core
// Depth-only phase: the water in shadow maps, only when a scene asks it to cast.
void main() {}
