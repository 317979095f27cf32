#version 460
#extension GL_GOOGLE_include_directive : require
// Multigrid passes over a whole level (kernels/multigrid.glsl, modes 0-3).
#include "multigrid.glsl"
