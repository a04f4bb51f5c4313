#version 460
// The frame graph test's tint pass (frame_graph_test.cpp): its blend multiplies what RT0 holds by
// the blend constant, so what this writes is never seen.
layout(location = 0) out vec4 out_color;

void main() { out_color = vec4(1.0); }
