//! Bounding volumes and spatial indices (ch. 10): answering "which objects overlap this box",
//! "which lie within this distance of a point" and "what does this ray hit first" in sub-linear
//! time instead of testing every object.
//!
//! Every index stores objects as `(id, Aabb)` pairs and answers the same three queries through
//! [`query::SpatialIndex`], so they can be swapped, compared against [`query::BruteForce`] and
//! benchmarked side by side. Items refer to siblings through full paths
//! (`super::aabb::Aabb`), so each file can also be compiled on its own.
pub mod aabb;
pub mod bounds;
pub mod bsp;
pub mod bvh;
pub mod grid;
pub mod kdtree;
pub mod mixed;
pub mod query;
pub mod rtree;
pub mod tree;

pub use aabb::{Aabb, Ray};
pub use query::{BruteForce, DynamicIndex, SpatialIndex};

#[cfg(test)]
pub(crate) mod check;
