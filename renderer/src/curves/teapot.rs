//! The Utah (Newell) teapot as data (book 11.3.3, bicubic Bezier patches): 32 bicubic patches
//! over 306 control points, parsed from `assets/teapot/newell-teapot.txt` (public domain data,
//! embedded with `include_str!`), and its tessellation.
//!
//! File format (text): `#` lines and blank lines are ignored; the first data line is the patch
//! count P; then P lines of 16 comma-separated 1-based control-point indices, row-major (entry
//! 4·i + j is P_ij, i along u); then the vertex count V; then V lines `x,y,z`. Whitespace
//! around numbers is allowed.
//!
//! Coordinates are kept as in the data: z up, base at z = 0, lid knob at z = 3.15, spout
//! toward +x, handle toward −x. Nothing is rotated; a y-up caller rotates by −90° about x.
//! The data's row order makes p_u × p_v point into the teapot, so each patch is transposed on
//! load: p_u × p_v then points outward and meshes use the default (unflipped) orientation.
//! As in the original, the spout and handle penetrate the body, the lid rests on the rim
//! without sharing its edge, and the spout tip is open.
//!
//! The lid gap: the data's lid ends at the circle r = 1.3, z = 2.4 and the rim begins at
//! r = 1.4, z = 2.4, so an annulus 0.1 wide is open between them (a gap in the patch data, not
//! a tessellation crack: the existing edges are tessellated exactly). Seen from above at a
//! grazing angle it is a sub-pixel sliver, which large renders show as a dashed bright line
//! along the lid's front rim. [`teapot_mesh`] and [`teapot_patches_welded`] close it with
//! [`lid_seam_patches`], four flat ruled patches from the lid's edge to the rim's whose
//! boundaries are those edges' own control points, so the welded surface is watertight there.
use glam::DVec3;

use crate::curves::surface::{tessellate_patches, BezierPatch, SurfaceError};
use crate::mesh::Mesh;

/// The embedded Newell teapot data file.
pub const NEWELL_TEAPOT_DATA: &str = include_str!("../../../assets/teapot/newell-teapot.txt");

/// Why teapot-format text could not be parsed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TeapotError {
    #[error("data ends before the {0}")]
    UnexpectedEnd(&'static str),
    #[error("line {line}: '{text}' is not a valid {what}")]
    BadNumber {
        line: usize,
        text: String,
        what: &'static str,
    },
    #[error("line {line}: expected {expected} comma-separated values, found {found}")]
    WrongArity {
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("line {line}: control-point index {index} is outside 1..={vertices}")]
    IndexOutOfRange {
        line: usize,
        index: usize,
        vertices: usize,
    },
    #[error("line {line}: unexpected data after the last vertex")]
    TrailingData { line: usize },
    #[error(transparent)]
    Patch(#[from] SurfaceError),
}

/// Parsed teapot-format data: patches as 0-based indices into `vertices`.
#[derive(Clone, Debug, PartialEq)]
pub struct TeapotData {
    /// 16 control-point indices per patch (0-based), row-major: entry 4·i + j is P_ij.
    pub patches: Vec<[usize; 16]>,
    /// The control points.
    pub vertices: Vec<DVec3>,
}

impl TeapotData {
    /// Parses teapot-format text (see the module docs); indices are range-checked.
    pub fn parse(text: &str) -> Result<TeapotData, TeapotError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(k, l)| (k + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let patch_count = count(&mut lines, "patch count")?;
        let mut rows = Vec::with_capacity(patch_count.min(1 << 16));
        for _ in 0..patch_count {
            let (line, l) = lines
                .next()
                .ok_or(TeapotError::UnexpectedEnd("patch indices"))?;
            let mut idx = [0usize; 16];
            for (slot, f) in idx.iter_mut().zip(split(line, l, 16)?) {
                *slot = f.parse().map_err(|_| TeapotError::BadNumber {
                    line,
                    text: f.to_string(),
                    what: "control-point index",
                })?;
            }
            rows.push((line, idx));
        }
        let vertex_count = count(&mut lines, "vertex count")?;
        let mut vertices = Vec::with_capacity(vertex_count.min(1 << 20));
        for _ in 0..vertex_count {
            let (line, l) = lines.next().ok_or(TeapotError::UnexpectedEnd("vertices"))?;
            let mut xyz = [0.0; 3];
            for (slot, f) in xyz.iter_mut().zip(split(line, l, 3)?) {
                *slot = f
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| TeapotError::BadNumber {
                        line,
                        text: f.to_string(),
                        what: "coordinate",
                    })?;
            }
            vertices.push(DVec3::from_array(xyz));
        }
        if let Some((line, _)) = lines.next() {
            return Err(TeapotError::TrailingData { line });
        }
        let n = vertices.len();
        let mut patches = Vec::with_capacity(rows.len());
        for (line, idx) in rows {
            if let Some(&index) = idx.iter().find(|&&i| i == 0 || i > n) {
                return Err(TeapotError::IndexOutOfRange {
                    line,
                    index,
                    vertices: n,
                });
            }
            patches.push(idx.map(|i| i - 1));
        }
        Ok(TeapotData { patches, vertices })
    }

    /// The patches as written (rows of the index table along u; not transposed).
    pub fn bezier_patches(&self) -> Result<Vec<BezierPatch>, TeapotError> {
        self.patches
            .iter()
            .map(|idx| {
                let mut grid = [[DVec3::ZERO; 4]; 4];
                for (k, &i) in idx.iter().enumerate() {
                    grid[k / 4][k % 4] = self.vertices[i];
                }
                Ok(BezierPatch::bicubic(grid)?)
            })
            .collect()
    }
}

/// Parses teapot-format text into bicubic patches, as written (no transposition).
pub fn parse_bezier_patches(text: &str) -> Result<Vec<BezierPatch>, TeapotError> {
    TeapotData::parse(text)?.bezier_patches()
}

/// Reads a count line.
fn count<'a>(
    lines: &mut impl Iterator<Item = (usize, &'a str)>,
    what: &'static str,
) -> Result<usize, TeapotError> {
    let (line, l) = lines.next().ok_or(TeapotError::UnexpectedEnd(what))?;
    l.parse::<usize>().map_err(|_| TeapotError::BadNumber {
        line,
        text: l.to_string(),
        what,
    })
}

/// Splits a comma-separated line into exactly `n` trimmed fields.
fn split(line: usize, l: &str, n: usize) -> Result<Vec<&str>, TeapotError> {
    let fields: Vec<&str> = l.split(',').map(str::trim).collect();
    if fields.len() != n {
        return Err(TeapotError::WrongArity {
            line,
            expected: n,
            found: fields.len(),
        });
    }
    Ok(fields)
}

/// The 32 teapot patches, z up, each transposed so that p_u × p_v points outward.
pub fn teapot_patches() -> Result<Vec<BezierPatch>, TeapotError> {
    Ok(parse_bezier_patches(NEWELL_TEAPOT_DATA)?
        .iter()
        .map(BezierPatch::transposed)
        .collect())
}

/// The four patches that close the lid gap (module doc): for each quarter, the lid's lower
/// edge (r = 1.3) and the rim's inner edge (r = 1.4) as the v = 0 and v = 1 rows, linear in v
/// between them (control rows at v = 1/3 and 2/3), oriented so p_u × p_v points up (+z).
pub fn lid_seam_patches() -> Result<Vec<BezierPatch>, TeapotError> {
    seams_of(&teapot_patches()?)
}

/// [`lid_seam_patches`] of already-parsed data patches.
fn seams_of(patches: &[BezierPatch]) -> Result<Vec<BezierPatch>, TeapotError> {
    use crate::curves::surface::{PatchEdge, Surface};
    let circle = |p: &BezierPatch, r: f64| -> Option<Vec<DVec3>> {
        PatchEdge::ALL
            .iter()
            .map(|&e| p.edge_controls(e))
            .find(|c| {
                c.iter().all(|q| (q.z - 2.4).abs() < 1e-12)
                    && [c[0], c[3]]
                        .iter()
                        .all(|q| (q.truncate().length() - r).abs() < 1e-12)
            })
    };
    let lids: Vec<Vec<DVec3>> = patches.iter().filter_map(|p| circle(p, 1.3)).collect();
    let rims: Vec<Vec<DVec3>> = patches.iter().filter_map(|p| circle(p, 1.4)).collect();
    let missing = |what| TeapotError::UnexpectedEnd(what);
    if lids.len() != 4 || rims.len() != 4 {
        return Err(missing("four lid and four rim edges at z = 2.4"));
    }
    let angle = |q: DVec3| q.y.atan2(q.x);
    let mut out = Vec::with_capacity(4);
    for lid in &lids {
        // The rim quarter over the same angles, in the same direction.
        let same = |a: DVec3, b: DVec3| (angle(a) - angle(b)).abs() < 1e-9;
        let rim = rims
            .iter()
            .find_map(|r| {
                if same(r[0], lid[0]) && same(r[3], lid[3]) {
                    Some(r.clone())
                } else if same(r[3], lid[0]) && same(r[0], lid[3]) {
                    Some(r.iter().rev().copied().collect())
                } else {
                    None
                }
            })
            .ok_or(missing("a rim edge over a lid edge's angles"))?;
        let rows: Vec<Vec<DVec3>> = (0..4)
            .map(|i| {
                (0..4)
                    .map(|j| lid[i].lerp(rim[i], j as f64 / 3.0))
                    .collect()
            })
            .collect();
        let mut patch = BezierPatch::new(rows)?;
        let j = patch.jet(0.5, 0.5);
        if j.pu.cross(j.pv).z < 0.0 {
            patch = BezierPatch::new(patch.control_points().iter().rev().cloned().collect())?;
        }
        out.push(patch);
    }
    Ok(out)
}

/// The 32 data patches then the 4 [`lid_seam_patches`]: the teapot without its lid gap.
pub fn teapot_patches_welded() -> Result<Vec<BezierPatch>, TeapotError> {
    let mut p = teapot_patches()?;
    let seams = seams_of(&p)?;
    p.extend(seams);
    Ok(p)
}

/// The teapot as one triangle mesh, each of [`teapot_patches_welded`]'s 36 patches
/// tessellated `level × level` (level ≥ 1): 36·(level+1)² vertices, outward normals, z up.
pub fn teapot_mesh(level: usize) -> Result<Mesh, TeapotError> {
    let patches = teapot_patches_welded()?;
    Ok(tessellate_patches(&patches, level, level, "teapot", false)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curves::basis::bernstein;
    use crate::curves::surface::{PatchEdge, Surface};
    use glam::Vec3;

    fn data() -> TeapotData {
        TeapotData::parse(NEWELL_TEAPOT_DATA).unwrap()
    }

    #[test]
    fn data_has_32_patches_over_306_vertices() {
        let d = data();
        assert_eq!(d.patches.len(), 32);
        assert_eq!(d.vertices.len(), 306);
        assert_eq!(teapot_patches().unwrap().len(), 32);
        // Only the four near-duplicates of the knob tip (0, ±0.002, 3.15), (±0.002, 0, 3.15)
        // are never referenced: the lid patches collapse onto vertex 204 = (0, 0, 3.15) instead.
        let mut used = vec![false; 306];
        d.patches.iter().flatten().for_each(|&i| used[i] = true);
        let unused: Vec<usize> = (0..306).filter(|&i| !used[i]).map(|i| i + 1).collect();
        assert_eq!(unused, [205, 206, 216, 223]);
        for i in unused {
            let p = d.vertices[i - 1];
            assert!((p - DVec3::new(0.0, 0.0, 3.15)).length() < 0.0021);
        }
    }

    #[test]
    fn control_point_and_surface_extents() {
        let d = data();
        let lo = d.vertices.iter().fold(DVec3::INFINITY, |a, p| a.min(*p));
        let hi = d
            .vertices
            .iter()
            .fold(DVec3::NEG_INFINITY, |a, p| a.max(*p));
        assert_eq!(lo, DVec3::new(-3.0, -2.0, 0.0));
        assert_eq!(hi, DVec3::new(3.525, 2.0, 3.15));
        // The surface spans the well-known extents x ∈ [−3, ≈3.43], y ∈ [−2, 2], z ∈ [0, 3.15]:
        // the spout tip's x maximum is that of the symmetric (y = 0) Bezier curve with x control
        // values 3.3, 3.525, 3.45, 3.2, sampled here directly with Bernstein polynomials.
        let tip = (0..=10_000)
            .map(|k| {
                let t = k as f64 / 10_000.0;
                [3.3, 3.525, 3.45, 3.2]
                    .iter()
                    .enumerate()
                    .map(|(i, x)| x * bernstein(3, i, t))
                    .sum::<f64>()
            })
            .fold(f64::NEG_INFINITY, f64::max);
        assert!((3.40..3.45).contains(&tip));
        let (mlo, mhi) = teapot_mesh(24).unwrap().bounds();
        assert!(
            (mlo - Vec3::new(-3.0, -2.0, 0.0)).abs().max_element() < 1e-5,
            "{mlo}"
        );
        assert!(
            (mhi - Vec3::new(tip as f32, 2.0, 3.15)).abs().max_element() < 1e-4,
            "{mhi}"
        );
    }

    /// A boundary curve's control points, possibly reversed, compared by value.
    fn same_curve(a: &[DVec3], b: &[DVec3]) -> bool {
        let eq = |x: &DVec3, y: &DVec3| (*x - *y).length() < 1e-12;
        a.iter().zip(b).all(|(x, y)| eq(x, y))
            || a.iter().zip(b.iter().rev()).all(|(x, y)| eq(x, y))
    }

    #[test]
    fn patch_boundaries_coincide_except_known_openings() {
        let patches = teapot_patches().unwrap();
        let (mut unmatched, mut collapsed) = (Vec::new(), Vec::new());
        for (k, p) in patches.iter().enumerate() {
            for e in PatchEdge::ALL {
                let c = p.edge_controls(e);
                if c.iter().all(|q| *q == c[0]) {
                    // Degenerate edge: the whole boundary is one point.
                    collapsed.push(c[0]);
                    continue;
                }
                let shared = patches
                    .iter()
                    .enumerate()
                    .filter(|&(o, _)| o != k)
                    .any(|(_, q)| {
                        PatchEdge::ALL
                            .iter()
                            .any(|&f| same_curve(&c, &q.edge_controls(f)))
                    });
                if !shared {
                    unmatched.push((k, c));
                }
            }
        }
        // The lid top (knob tip) and the bottom centre collapse, four patches each.
        assert_eq!(collapsed.len(), 8);
        assert_eq!(
            collapsed
                .iter()
                .filter(|p| **p == DVec3::new(0.0, 0.0, 3.15))
                .count(),
            4
        );
        assert_eq!(collapsed.iter().filter(|p| **p == DVec3::ZERO).count(), 4);
        // Known open boundaries of the original teapot: the lid floats on the rim (neither edge
        // is shared), spout and handle penetrate the body, the spout tip is open.
        let (mut rim, mut lid, mut handle, mut spout) = (0, 0, 0, 0);
        for (k, c) in &unmatched {
            let radius = |p: DVec3| p.truncate().length();
            let (a, b) = (c[0], c[3]);
            let at = |r: f64| a.z == 2.4 && b.z == 2.4 && radius(a) == r && radius(b) == r;
            if at(1.4) {
                rim += 1;
            } else if at(1.3) {
                lid += 1;
            } else if (12..16).contains(k) {
                handle += 1; // the two handle ends on the body
            } else if (16..20).contains(k) {
                spout += 1; // spout base on the body and spout tip
            } else {
                panic!("patch {k}: unexpected open boundary {c:?}");
            }
        }
        assert_eq!((rim, lid, handle, spout), (4, 4, 4, 4), "{unmatched:?}");
        // Every other boundary (128 − 8 − 16 = 104) is shared with exactly-equal control points.
    }

    /// Boundary edges of a mesh after merging vertices at the same position (1e-5): edges one
    /// triangle uses, as pairs of positions.
    fn open_edges(m: &Mesh) -> Vec<(Vec3, Vec3)> {
        use std::collections::HashMap;
        let key = |p: Vec3| (p * 1e5).round().as_ivec3().to_array();
        type Key = ([i32; 3], [i32; 3]);
        let mut count: HashMap<Key, (u32, Vec3, Vec3)> = HashMap::new();
        for t in m.indices.chunks_exact(3) {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                let (pa, pb) = (
                    Vec3::from(m.vertices[a as usize].pos),
                    Vec3::from(m.vertices[b as usize].pos),
                );
                let (ka, kb) = (key(pa), key(pb));
                if ka == kb {
                    continue;
                }
                let k = if ka < kb { (ka, kb) } else { (kb, ka) };
                count.entry(k).or_insert((0, pa, pb)).0 += 1;
            }
        }
        count
            .into_values()
            .filter(|(n, _, _)| *n == 1)
            .map(|(_, a, b)| (a, b))
            .collect()
    }

    /// The lid gap is in the data (open edges on the circles r = 1.3 and 1.4 at z = 2.4, the
    /// dashed line of large `ibl` renders) and the seam patches close it: their edges are the
    /// lid's and the rim's own control points, they face up, and the welded mesh has no open
    /// edge left between lid and rim.
    #[test]
    fn the_lid_gap_is_in_the_data_and_the_seam_closes_it() {
        let near_lid = |(a, b): &(Vec3, Vec3)| {
            [a, b].iter().all(|p| {
                let r = p.truncate().length();
                (p.z - 2.4).abs() < 1e-4 && (1.29..1.41).contains(&r)
            })
        };
        let level = 8;
        let data =
            tessellate_patches(&teapot_patches().unwrap(), level, level, "t", false).unwrap();
        let gap = open_edges(&data).iter().filter(|e| near_lid(e)).count();
        // Both circles, each 4 quarters of `level` segments.
        assert_eq!(gap, 2 * 4 * level, "open edges at the lid in the data");
        let welded = teapot_mesh(level).unwrap();
        let left: Vec<_> = open_edges(&welded).into_iter().filter(near_lid).collect();
        assert!(left.is_empty(), "{left:?}");

        let seams = lid_seam_patches().unwrap();
        assert_eq!(seams.len(), 4);
        let data = teapot_patches().unwrap();
        let edges: Vec<Vec<DVec3>> = data
            .iter()
            .flat_map(|p| PatchEdge::ALL.map(|e| p.edge_controls(e)))
            .collect();
        for s in &seams {
            for e in [PatchEdge::V0, PatchEdge::V1] {
                let c = s.edge_controls(e);
                assert!(edges.iter().any(|d| same_curve(&c, d)), "{e:?} {c:?}");
            }
            let j = s.jet(0.5, 0.5);
            let n = j.pu.cross(j.pv).normalize();
            assert!((n - DVec3::Z).length() < 1e-9, "{n}");
            // Flat, at z = 2.4, between the radii.
            let p = j.p;
            assert!((p.z - 2.4).abs() < 1e-12 && (1.3..1.4).contains(&p.truncate().length()));
        }
    }

    #[test]
    fn mesh_is_valid_outward_and_has_no_nan_normals() {
        let level = 6;
        let m = teapot_mesh(level).unwrap();
        m.validate().unwrap();
        // 32 data patches and 4 lid seam patches.
        assert_eq!(m.vertices.len(), 36 * (level + 1) * (level + 1));
        // 8 patches with a collapsed edge each lose one triangle per segment along it.
        assert_eq!(m.triangle_count(), 36 * 2 * level * level - 8 * level);
        for v in &m.vertices {
            let n = Vec3::from(v.normal);
            assert!(n.is_finite() && (n.length() - 1.0).abs() < 1e-5);
        }
        for tri in m.indices.chunks_exact(3) {
            let p = |k: u32| Vec3::from(m.vertices[k as usize].pos);
            let face = (p(tri[1]) - p(tri[0])).cross(p(tri[2]) - p(tri[0]));
            let avg: Vec3 = tri
                .iter()
                .map(|&k| Vec3::from(m.vertices[k as usize].normal))
                .sum();
            assert!(face.dot(avg) > 0.0);
        }
        // Outward: the divergence-theorem volume of the (almost closed) surface is positive, and
        // the collapsed points have the axis normals: +z at the knob top, −z at the base centre.
        let vol: f32 = m
            .indices
            .chunks_exact(3)
            .map(|t| {
                let p = |k: u32| Vec3::from(m.vertices[k as usize].pos);
                p(t[0]).dot(p(t[1]).cross(p(t[2]))) / 6.0
            })
            .sum();
        assert!(vol > 20.0, "volume {vol}");
        for v in &m.vertices {
            let (p, n) = (Vec3::from(v.pos), Vec3::from(v.normal));
            if (p - Vec3::new(0.0, 0.0, 3.15)).length() < 1e-6 {
                assert!(n.z > 0.999, "knob top normal {n}");
            }
            if p.length() < 1e-6 {
                assert!(n.z < -0.999, "base centre normal {n}");
            }
        }
        // The body patches (5–12 in the data) face away from the z axis.
        let patches = teapot_patches().unwrap();
        for p in &patches[4..12] {
            for (u, v) in [(0.2, 0.3), (0.5, 0.5), (0.9, 0.7)] {
                let (q, n) = (p.position(u, v), p.normal(u, v).unwrap());
                assert!(n.truncate().dot(q.truncate()) > 0.0);
            }
        }
        assert!(teapot_mesh(0).is_err());
    }

    #[test]
    fn malformed_data_is_an_error() {
        let good = "2\n1,2,3,4,1,2,3,4,1,2,3,4,1,2,3,4\n4,3,2,1,4,3,2,1,4,3,2,1,4,3,2,1\n4\n0,0,0\n1,0,0\n1,1,0\n0,1,0\n";
        assert_eq!(parse_bezier_patches(good).unwrap().len(), 2);
        assert_eq!(
            TeapotData::parse("").unwrap_err(),
            TeapotError::UnexpectedEnd("patch count")
        );
        assert!(matches!(
            TeapotData::parse("x\n"),
            Err(TeapotError::BadNumber {
                line: 1,
                what: "patch count",
                ..
            })
        ));
        let short = good.replace("1,2,3,4,1,2,3,4,1,2,3,4,1,2,3,4", "1,2,3");
        assert_eq!(
            TeapotData::parse(&short).unwrap_err(),
            TeapotError::WrongArity {
                line: 2,
                expected: 16,
                found: 3
            }
        );
        let range = good.replace("4,3,2,1,4", "4,3,2,9,4");
        assert_eq!(
            TeapotData::parse(&range).unwrap_err(),
            TeapotError::IndexOutOfRange {
                line: 3,
                index: 9,
                vertices: 4
            }
        );
        let zero = good.replace("4,3,2,1,4", "0,3,2,1,4");
        assert!(matches!(
            TeapotData::parse(&zero),
            Err(TeapotError::IndexOutOfRange { index: 0, .. })
        ));
        let coord = good.replace("1,1,0", "1,one,0");
        assert!(matches!(
            TeapotData::parse(&coord),
            Err(TeapotError::BadNumber {
                line: 7,
                what: "coordinate",
                ..
            })
        ));
        let nan = good.replace("1,1,0", "1,NaN,0");
        assert!(matches!(
            TeapotData::parse(&nan),
            Err(TeapotError::BadNumber { .. })
        ));
        assert_eq!(
            TeapotData::parse(&good[..good.len() - 6]).unwrap_err(),
            TeapotError::UnexpectedEnd("vertices")
        );
        assert_eq!(
            TeapotData::parse(&format!("{good}5,5,5\n")).unwrap_err(),
            TeapotError::TrailingData { line: 9 }
        );
        // Comments and blank lines are skipped.
        assert!(TeapotData::parse(&format!("# header\n\n{good}")).is_ok());
    }
}
