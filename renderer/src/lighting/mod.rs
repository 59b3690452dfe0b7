//! Lighting (ch. 13): every lighting model of the book with its GLSL twin in
//! shaders-glsl/common/lighting.glsl ([`models`]), their hemisphere integrals (albedo,
//! reciprocity: [`energy`]), real spherical harmonics (13.17, [`sh`]), and the environment
//! conventions, procedural sky and Half-Life 2 ambient cube of 13.16 ([`env`]); deferred
//! shading of 16.13 (G-buffer normal encoding, depth to z_eye, point lights: [`deferred`]); the
//! non-photorealistic models of ch. 19 ([`npr`]).
pub mod deferred;
pub mod energy;
pub mod env;
pub mod models;
pub mod npr;
pub mod sh;
