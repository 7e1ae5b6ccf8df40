#version 450
#extension GL_GOOGLE_include_directive : require
// Depth from a light for scenes where nothing is cut out: positions only and no fragment
// stage, so the rasteriser writes depth alone.
layout(location = 0) in vec3 in_position;

#include "shadow_frame.glsl"

void main() { gl_Position = shadow_clip_position(in_position); }
