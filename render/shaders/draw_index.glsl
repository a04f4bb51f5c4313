// The draw's index into the per-draw buffers (DrawData, the shadow matrices, the forward lists,
// PrebakedLight's per-draw words), pushed before each draw at offset 0 of the push constants of
// every pipeline built on the geometry pass's vertex shaders (geometry, shadow, forward
// multi-pass, transparent; render/src/passes/core.h kDrawIndexPushBytes).
//
// Why not gl_InstanceIndex (firstInstance) or a flat varying: lavapipe loads a storage buffer
// at an index it cannot prove uniform one lane and one component at a time, behind a branch
// each (a DrawData is 64 such loads per batch of 8 vertices), while an index from a push
// constant is provably uniform and costs one scalar load per component (docs/RENDERING.md
// "Loads lavapipe cannot prove uniform").
#ifndef HALOGEN_DRAW_INDEX_GLSL
#define HALOGEN_DRAW_INDEX_GLSL
layout(push_constant) uniform DrawIndexBlock { uint u_draw_index; };
#endif
