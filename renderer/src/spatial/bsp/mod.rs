//! Binary space partitioning tree of polygons (10.6; its hidden-surface use is 8.5.2).
//!
//! Every node holds a splitter plane `(p, n) + d = 0`, the polygons lying in it and two
//! subtrees, one per open half-space. Polygons crossing a splitter are cut in two, so each
//! piece lives in exactly one node, and a traversal that visits, at every node, the half-space
//! without the eye first yields a painter's (back-to-front) order for any eye point.
//!
//! Choices the book leaves open:
//! - polygons coplanar with the splitter stay at its node (the book's code sends them to the
//!   positive list); both traversals emit them between the two subtrees;
//! - an eye on a splitter plane (signed distance ≤ 0, so also exactly 0) takes the book's
//!   "else" branch: positive subtree first. Either order is correct there, since from a point
//!   on the plane no line of sight passes from one open half-space into the other;
//! - the tree is a flat `Vec` of nodes with `u32` links (children and parent), built with an
//!   explicit work list and walked without recursion or a stack, so degenerate inputs that
//!   make the tree as deep as the polygon count cannot overflow the call stack.
mod polygon;
#[cfg(test)]
mod testing;
mod traversal;
mod tree;

pub use polygon::{Plane, Polygon, Side};
pub use traversal::{Hit, Order};
pub use tree::{BspStats, BspTree, BuildOptions, SkipReason, Skipped, Splitter, DEFAULT_EPS};

/// "No node" in child and parent links.
const NONE: u32 = u32::MAX;
