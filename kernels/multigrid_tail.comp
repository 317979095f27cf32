#version 460
#extension GL_GOOGLE_include_directive : require
// The multigrid levels of at most 1024 cells in one workgroup (kernels/multigrid.glsl, mode 4).
#define MG_TAIL
#include "multigrid.glsl"
