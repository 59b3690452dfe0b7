//! How many cells a grid (10.2, 10.3) gets: explicit counts, a cell size, or a target number of
//! objects per cell spread over the box's axes, within the cell limits.
use super::super::aabb::Aabb;

/// Most cells in one grid (or one level of a nested grid); larger requests are halved along
/// their longest axis until they fit.
pub const MAX_CELLS: u64 = 1 << 24;
/// Most cells along one axis.
pub const MAX_AXIS_CELLS: u32 = 1 << 16;
/// Objects per cell aimed at by [`GridResolution::default`]: about N cells in all, i.e. about
/// ∛N per axis for a cube, scaled by the box's aspect.
pub const DEFAULT_PER_CELL: f32 = 1.0;

/// How many cells a grid gets. An axis along which the box has no extent always gets one cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GridResolution {
    /// Exactly these counts per axis (at least 1 each).
    Cells([u32; 3]),
    /// Cells of about this side length (`ceil(extent / size)` per axis).
    CellSize(f32),
    /// About this many objects per cell on average: `N / per_cell` cells, split among the axes
    /// in proportion to the box's extents (flat axes get one cell).
    PerCell(f32),
}

impl Default for GridResolution {
    fn default() -> Self {
        GridResolution::PerCell(DEFAULT_PER_CELL)
    }
}

impl GridResolution {
    /// Cell counts for `n_items` objects in `bounds`. A non-positive or non-finite size or
    /// density falls back to the default.
    pub fn cells(self, bounds: &Aabb, n_items: usize) -> [u32; 3] {
        let e = bounds.extent();
        let e = [f64::from(e.x), f64::from(e.y), f64::from(e.z)];
        let raw = match self {
            GridResolution::Cells(c) => c.map(f64::from),
            GridResolution::CellSize(s) if s.is_finite() && s > 0.0 => {
                e.map(|x| (x / f64::from(s)).ceil())
            }
            GridResolution::PerCell(l) if l.is_finite() && l > 0.0 => {
                cells_for_count(e, n_items as f64 / f64::from(l))
            }
            _ => cells_for_count(e, n_items as f64 / f64::from(DEFAULT_PER_CELL)),
        };
        let mut n = [1u32; 3];
        for ((n, &r), &e) in n.iter_mut().zip(&raw).zip(&e) {
            if e > 0.0 && r >= 1.0 {
                *n = r.min(f64::from(MAX_AXIS_CELLS)) as u32;
            }
        }
        while n.iter().map(|&x| u64::from(x)).product::<u64>() > MAX_CELLS {
            let a = (0..3).max_by_key(|&a| n[a]).unwrap_or(0);
            n[a] = (n[a] / 2).max(1);
        }
        n
    }
}

/// Per-axis counts giving about `target` cells of equal sides over the non-flat axes.
fn cells_for_count(e: [f64; 3], target: f64) -> [f64; 3] {
    let target = target.max(1.0);
    let mut active = e.map(|x| x > 0.0);
    loop {
        let d = active.iter().filter(|&&x| x).count();
        if d == 0 {
            return [1.0; 3];
        }
        let vol: f64 = (0..3).filter(|&a| active[a]).map(|a| e[a]).product();
        let side = (vol / target).powf(1.0 / d as f64);
        let mut changed = false;
        for a in 0..3 {
            // An axis thinner than one cell gets exactly one; share the cells among the rest.
            if active[a] && e[a] / side < 1.0 {
                active[a] = false;
                changed = true;
            }
        }
        if !changed {
            return std::array::from_fn(|a| {
                if active[a] {
                    (e[a] / side).round().max(1.0)
                } else {
                    1.0
                }
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::super::check::b;
    use super::*;

    #[test]
    fn default_resolution_is_about_one_object_per_cell_scaled_by_aspect() {
        let cube = b([0.0; 3], [1.0; 3]);
        assert_eq!(GridResolution::default().cells(&cube, 1000), [10, 10, 10]);
        let slab = b([0.0; 3], [4.0, 2.0, 1.0]);
        assert_eq!(GridResolution::default().cells(&slab, 512), [16, 8, 4]);
        // Flat in z: the cells go to x and y.
        let flat = b([0.0; 3], [10.0, 10.0, 0.0]);
        assert_eq!(GridResolution::default().cells(&flat, 100), [10, 10, 1]);
        // Very thin in z: one cell there, the rest shared by x and y.
        let thin = b([0.0; 3], [10.0, 10.0, 0.01]);
        assert_eq!(GridResolution::default().cells(&thin, 100), [10, 10, 1]);
        assert_eq!(GridResolution::PerCell(8.0).cells(&cube, 1000), [5, 5, 5]);
        assert_eq!(GridResolution::CellSize(0.3).cells(&slab, 0), [14, 7, 4]);
        assert_eq!(GridResolution::default().cells(&cube, 0), [1, 1, 1]);
        let huge = GridResolution::Cells([u32::MAX; 3]).cells(&cube, 1);
        assert!(huge.iter().map(|&n| n as u64).product::<u64>() <= MAX_CELLS);
        assert_eq!(
            GridResolution::CellSize(f32::NAN).cells(&cube, 1000),
            [10, 10, 10]
        );
    }
}
