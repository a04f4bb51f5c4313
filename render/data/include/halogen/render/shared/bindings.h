// Descriptor set and binding numbers, and the values shaders switch on: the one definition of
// the shader interface, compiled by GLSL (every shader through common.glsl) and by C++ (the pass
// modules' set layouts and descriptor writes, render/src/passes/). No number below is written
// anywhere else.
#ifndef HALOGEN_BINDINGS_H
#define HALOGEN_BINDINGS_H

// Set 0, bound by every pass: the view and what draws and lights index.
#define HALOGEN_SET_FRAME 0
#define HALOGEN_BINDING_VIEW 0           // ViewData (uniform)
#define HALOGEN_BINDING_DRAWS 1          // DrawData[] (shadow passes: mat4[] object -> light clip)
#define HALOGEN_BINDING_LOCAL_LIGHTS 2   // LocalLightData[]: the tiled and forward methods
#define HALOGEN_BINDING_FORWARD_LISTS 3  // per draw, its lights: forward_single_pass

// Set 1 of the geometry passes: the material.
#define HALOGEN_SET_MATERIAL 1
#define HALOGEN_BINDING_MATERIAL 0           // MaterialData (uniform)
#define HALOGEN_BINDING_MATERIAL_TEXTURES 1  // 5 textures: base colour, normal, metal-rough, occlusion, emissive

// Set 2 of the geometry pipelines that draw pre-baked light (gbuffer_ibl.frag, gbuffer_lightmap.*):
// the IBL and the lightmaps.
#define HALOGEN_SET_PREBAKED 2
#define HALOGEN_BINDING_IBL_ATLAS 0  // the objects' 8x8 maps (render/ibl.h), kIblAtlasTilesPerRow to a row
#define HALOGEN_BINDING_IBL_SH 1     // per map its nine coefficients (vec4 each): RendererSettings::ibl_map false
// Per draw of the geometry, weapon and transparent passes (uvec2): x its IBL map (DrawPart::ibl), y (as int)
// its lightmap UVs' first entry minus its vertex offset, so entry y + gl_VertexIndex is its vertex's.
#define HALOGEN_BINDING_PREBAKED_DRAWS 2
#define HALOGEN_BINDING_LIGHTMAP_PAGES 3  // the lightmap pages (2D array; GpuLightmaps)
#define HALOGEN_BINDING_LIGHTMAP_UVS 4    // vec4 per lightmapped vertex: u, v, page, 0
#define HALOGEN_IBL_ATLAS_TILES_PER_ROW 32

// Set 1 of the light passes and the output: the G-buffer and the shadows (the lighting set).
#define HALOGEN_SET_LIGHTING 1
#define HALOGEN_BINDING_GBUFFER_NORMAL 0       // RT1
#define HALOGEN_BINDING_GBUFFER_MOTION_SPEC 1  // RT2
#define HALOGEN_BINDING_GBUFFER_ALBEDO 2       // RT3
#define HALOGEN_BINDING_GBUFFER_DEPTH 3        // depth (the lighting layout)
#define HALOGEN_BINDING_SHADOW_MAP 4           // the local lights' D16 map (depth compare)
#define HALOGEN_BINDING_SHADOW_DATA 5          // ShadowData[] per shadow list
#define HALOGEN_BINDING_CASCADE_MAP 6          // the sun's cascades (depth compare)
#define HALOGEN_BINDING_SUN_SHADOW 7           // SunShadowData (uniform)

// Set 2 of the output pass: the accumulation.
#define HALOGEN_SET_OUTPUT 2
#define HALOGEN_BINDING_ACCUMULATION 0     // RT0 (multisampled: its 1x resolve)
#define HALOGEN_BINDING_ACCUMULATION_MS 1  // multisampled: RT0's samples (output_ms.frag)

// Set 2 of the post pass (post.frag; set 1 is the lighting set, for depth): the accumulation,
// the bloom's first level, the near and far colour-correction LUTs (3D).
#define HALOGEN_SET_POST 2
#define HALOGEN_BINDING_POST_ACCUMULATION 0
#define HALOGEN_BINDING_POST_BLOOM 1
#define HALOGEN_BINDING_POST_LUT_NEAR 2
#define HALOGEN_BINDING_POST_LUT_FAR 3
#define HALOGEN_BINDING_POST_BLURRED 4  // the motion-blurred accumulation (as RT0 stores it, RGBA16F)
#define HALOGEN_BINDING_POST_DOF 5      // the depth of field's half-size blurred image
#define HALOGEN_BINDING_POST_DOF_NEAR 6 // its near field, premultiplied by its coverage
#define HALOGEN_BINDING_POST_ACCUMULATION_MS 7  // multisampled: RT0's samples (post_ms.frag)
// Set 2 of the depth of field's prepare pass (set 1: the lighting set, for depth): RT0 or the
// motion-blurred accumulation, bilinear.
#define HALOGEN_SET_DOF_SOURCE 2
// Set 2 of the depth of field's gather: the near CoC's dilated tile maxima (binding
// HALOGEN_BINDING_BLOOM_SOURCE; set 1 is the half-size image).
#define HALOGEN_SET_DOF_TILES 2
// Set 2 of the motion blur's gather (set 1: the lighting set, for RT2 and depth).
#define HALOGEN_SET_MOTION_BLUR 2
#define HALOGEN_BINDING_MOTION_BLUR_SOURCE 0  // RT0
#define HALOGEN_BINDING_MOTION_BLUR_TILES 1   // the neighbourhood maximum per tile
// Set 1 of the bloom passes: the image a level is made from.
#define HALOGEN_SET_BLOOM 1
#define HALOGEN_BINDING_BLOOM_SOURCE 0

// Set 1 of the decal pass.
#define HALOGEN_SET_DECAL 1
#define HALOGEN_BINDING_DECAL_DEPTH 0
#define HALOGEN_BINDING_DECAL_ALBEDO 1  // the kinds' albedo, one array layer each
#define HALOGEN_BINDING_DECAL_NORMAL 2
#define HALOGEN_BINDING_DECALS 3        // DecalData[] per decal

// Set 1 of the tiled method's compute shaders: the G-buffer as in the lighting set (bindings 0..3),
// then RT0 as a storage image, the tiles' light masks and a window of HALOGEN_LIGHT_WINDOW of the
// frame's LocalLightData as a uniform buffer (dynamic offset: one window per shading dispatch).
// A window is 16 KiB, the uniform-buffer range every device allows. The per-pixel loop indexes
// the lights with its tile's mask bits; lavapipe gathers such a uniform-buffer load in one
// vector instruction per component, while a storage-buffer load it cannot prove uniform
// becomes a branchy scalar load per lane and component (docs/RENDERING.md "Loads lavapipe
// cannot prove uniform").
#define HALOGEN_SET_TILED 1
#define HALOGEN_BINDING_TILED_ACCUMULATION 4
#define HALOGEN_BINDING_TILE_MASKS 5
#define HALOGEN_BINDING_TILED_LIGHTS 6
#define HALOGEN_BINDING_TILED_COUNT 7  // the light evaluations the shading made (FrameStats::tiled_pixel_lights)
#define HALOGEN_LIGHT_WINDOW 128  // lights per window: 16384 bytes / sizeof(LocalLightData)

// The forward transparent pass (transparent*.frag): set 0 the frame, set 1 the material, set 3
// the lighting set (the sun's cascades), set 4 with IBL (transparent_ibl.frag) PrebakedLight's
// set (the HALOGEN_BINDING_IBL_* and PREBAKED_DRAWS bindings above).
#define HALOGEN_SET_TRANSPARENT 2
#define HALOGEN_BINDING_TRANSPARENT_LIGHTS 0  // LocalLightData[] of the frame's lights, in frame order
#define HALOGEN_SET_TRANSPARENT_PREBAKED 4
#define HALOGEN_NO_LIGHT 0xFFFFFFFFu           // render::kNoLight

// Set 2 of the particle passes (set 1 is the lighting set, for depth).
#define HALOGEN_SET_PARTICLES 2
#define HALOGEN_BINDING_PARTICLE_ATLAS 0      // the sprites (render::make_particle_atlas)
#define HALOGEN_BINDING_PARTICLE_DEPTH 1      // the low-resolution target's view depth (R32F, farthest per block)
#define HALOGEN_BINDING_PARTICLE_LIGHT 2      // the low-resolution target (RGBA16F: light, transmittance)

// What the output pass shows (render::GBufferView, its push constant).
#define HALOGEN_VIEW_FINAL 0
#define HALOGEN_VIEW_ALBEDO 1
#define HALOGEN_VIEW_NORMALS 2
#define HALOGEN_VIEW_SPEC_POWER 3
#define HALOGEN_VIEW_SPEC_INTENSITY 4
#define HALOGEN_VIEW_MOTION 5
#define HALOGEN_VIEW_DEPTH 6
#define HALOGEN_VIEW_SUN_OCCLUSION 7
#define HALOGEN_VIEW_INTENSITY 8
#define HALOGEN_VIEW_CASCADES 9
#define HALOGEN_VIEW_COUNT 10

#endif
