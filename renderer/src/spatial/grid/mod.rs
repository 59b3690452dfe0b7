//! Regular grid (10.2) and nested grid (10.3).
//!
//! A [`Grid`] splits the items' bounding box into n1×n2×n3 equal cells, each listing every
//! object whose closed box meets the cell; a [`NestedGrid`] gives crowded cells grids of their
//! own. Both answer the [`SpatialIndex`] queries exactly as brute force does, bit for bit:
//! - cell boundaries come from one function, `b_k = min(min + k·h, max)`; objects are listed by,
//!   and rays walk across, exactly these values, so rounding cannot lose an object;
//! - an object listed in several cells is reported once with no per-query state: only from the
//!   cell that owns a canonical point of it (box query: the query's min corner clamped into the
//!   object; radius query: the object's point nearest to the centre);
//! - the ray walk (3D-DDA, Amanatides–Woo) also visits the cells it only touches where it
//!   crosses two or three boundaries at once, and stops once the next cell is entered after the
//!   best hit so far.
//!
//! [`SpatialIndex`]: super::query::SpatialIndex
mod lattice;
mod nested;
mod regular;
mod resolution;
#[cfg(test)]
mod testing;

pub use nested::{NestedGrid, NestedGridParams, MAX_NESTED_DEPTH};
pub use regular::Grid;
pub use resolution::{GridResolution, DEFAULT_PER_CELL, MAX_AXIS_CELLS, MAX_CELLS};

const NONE: u32 = u32::MAX;

#[cfg(test)]
mod tests {
    use super::super::check::{
        assert_matches_brute_force, assert_queries_find_something, b, degenerate_scenes,
        lattice_4096, lattice_4096_queries, teapot_among_blocks, teapot_queries, INVERTED,
    };
    use super::testing::{grids, nested};
    use super::*;

    #[test]
    fn builders_reject_non_finite_or_inverted_boxes() {
        let nan = b([0.0; 3], [f32::NAN, 1.0, 1.0]);
        let inf = b([0.0; 3], [f32::INFINITY, 1.0, 1.0]);
        for bad in [nan, inf, INVERTED] {
            let items = [(0, b([0.0; 3], [1.0; 3])), (1, bad)];
            assert!(Grid::new(&items).is_none());
            assert!(NestedGrid::new(&items).is_none());
        }
    }

    #[test]
    fn degenerate_scenes_answer_like_brute_force() {
        let q = teapot_queries();
        for items in degenerate_scenes() {
            for g in grids(&items) {
                assert_matches_brute_force(&g, &items, &q);
            }
            for g in nested(&items) {
                assert_matches_brute_force(&g, &items, &q);
            }
        }
    }

    #[test]
    fn teapot_in_a_stadium_answers_like_brute_force() {
        let items = teapot_among_blocks();
        let q = teapot_queries();
        assert_queries_find_something(&items, &q);
        for g in grids(&items) {
            assert_matches_brute_force(&g, &items, &q);
        }
        for g in nested(&items) {
            assert_matches_brute_force(&g, &items, &q);
        }
    }

    #[test]
    fn scene_of_4096_objects_answers_like_brute_force() {
        let items = lattice_4096();
        let q = lattice_4096_queries();
        let g = Grid::new(&items).unwrap();
        let cells = g.cells().iter().product::<u32>();
        assert!((2048..=8192).contains(&cells), "{cells} cells");
        assert_matches_brute_force(&g, &items, &q);
        assert_matches_brute_force(&NestedGrid::new(&items).unwrap(), &items, &q);
    }
}
