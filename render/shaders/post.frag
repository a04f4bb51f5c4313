#version 460
// The post pass (docs/RENDERING.md "Post-processing"): RT0's HDR light (or the motion blur
// pass's image of it), blended with the depth of field's blur by the pixel's circle of
// confusion and covered by its blurred near field, times the exposure, plus the
// bloom, through the tone curve into display light; with colour correction or grain, encoded to
// sRGB, corrected by the near and far LUTs blended by depth, grain added, decoded again; written
// to the display image (whose sRGB format encodes: the shader writes linear). Each effect is a specialization constant, so
// a pipeline runs only what the frame has on (lavapipe runs both sides of a uniform branch).
#extension GL_GOOGLE_include_directive : require
#include "post_main.glsl"
