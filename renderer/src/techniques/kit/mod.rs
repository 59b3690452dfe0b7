//! Shared scaffolding of the techniques: the mesh pass, per-slot targets, the environment
//! precompute of ch. 13 and the book fixtures (the torus, the knot and their cameras). Kit pieces
//! know nothing of chapters; a chapter uses the kit and never another chapter.
pub mod compute;
pub mod environment;
pub mod filter_chain;
pub mod fixtures;
pub mod fullscreen;
pub mod gbuffer;
pub mod mesh_pass;
pub mod shadow;
pub mod targets;

pub use fixtures::{
    book_knot, book_torus, knot_camera, mesh_or_obj, model_at, texture_or_file, torus_camera,
    FRAME_PARAM, MESH_PARAM, MESH_PARAMS, MESH_TEXTURE_PARAMS, TEXTURE_PARAM, UP_PARAM,
};
pub use fullscreen::{nearest_sampler, ImagePass, ImagePassDesc, OutputPass};
pub use mesh_pass::{
    index_buffers, lit_material, uniform_buffer, Geometry, LineVertex, MeshBuffers, MeshScene,
    SceneOptions, Transform,
};
pub use targets::{depth_attachment, depth_image, ColorTarget, DepthPass, DEPTH_FORMAT};
