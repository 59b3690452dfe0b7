//! The grid configurations the grid tests run against.
use super::super::aabb::Aabb;
use super::{Grid, GridResolution, NestedGrid, NestedGridParams};

pub(super) fn grids(items: &[(u32, Aabb)]) -> Vec<Grid> {
    [
        GridResolution::default(),
        GridResolution::Cells([1, 1, 1]),
        GridResolution::Cells([7, 3, 5]),
        GridResolution::CellSize(4.0),
        GridResolution::PerCell(0.25),
    ]
    .into_iter()
    .map(|r| Grid::build(items, r).unwrap())
    .collect()
}

pub(super) fn nested(items: &[(u32, Aabb)]) -> Vec<NestedGrid> {
    let deep = NestedGridParams {
        top: GridResolution::Cells([2, 2, 2]),
        sub: GridResolution::Cells([3, 2, 2]),
        threshold: 2,
        max_depth: 4,
    };
    vec![
        NestedGrid::new(items).unwrap(),
        NestedGrid::build(items, deep).unwrap(),
    ]
}
