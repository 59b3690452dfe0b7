//! The BSP tree of polygons (10.6): its flat node and piece arrays, build options and
//! statistics, and the build (validation, splitter choice, splitting) from an explicit work list.
use super::super::aabb::Aabb;
use super::polygon::{edges, is_solid, Plane, Polygon, Side};
use super::NONE;

/// Default distance tolerance (scene units) of [`Polygon::classify`] and the build: a vertex
/// closer than this to a plane counts as on it. Suits scenes of extent ~1–1000; scale it with
/// the scene.
pub const DEFAULT_EPS: f32 = 1e-4;

/// Why an input polygon was left out of the tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SkipReason {
    TooFewVertices,
    NonFinite,
    /// Collinear vertices, or thinner than the tolerance.
    Degenerate,
    /// A vertex farther than the tolerance from the Newell plane.
    NonPlanar,
    /// A vertex farther than the tolerance outside some edge (also self-intersecting input).
    NonConvex,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Skipped {
    /// Position in the input sequence.
    pub index: usize,
    pub id: u32,
    pub reason: SkipReason,
}

/// How a node's splitter is chosen from its polygon list.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Splitter {
    /// The first polygon of the list (the book's simplest choice).
    First,
    /// Scores up to `candidates` polygons (all of them when the list is that short, else drawn
    /// pseudo-randomly from `seed`) by `split_weight·splits + (1 − split_weight)·|pos − neg|`
    /// (a split counts towards both sides) and takes the lowest score, the earliest on ties.
    /// `split_weight` is clamped to [0, 1] (NaN counts as 0.5); 0 candidates count as 1.
    Scored {
        candidates: usize,
        split_weight: f32,
        seed: u64,
    },
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuildOptions {
    pub splitter: Splitter,
    /// Distance tolerance; a negative or non-finite value means [`DEFAULT_EPS`].
    pub eps: f32,
}

impl Default for BuildOptions {
    fn default() -> Self {
        BuildOptions {
            splitter: Splitter::First,
            eps: DEFAULT_EPS,
        }
    }
}

/// What a build produced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BspStats {
    pub nodes: usize,
    /// Nodes on the longest root-to-leaf path (0 for an empty tree).
    pub depth: usize,
    /// Input polygons accepted.
    pub input: usize,
    /// Polygons stored (input polygons and pieces).
    pub pieces: usize,
    /// Stored pieces that result from splitting.
    pub split_pieces: usize,
    /// Split operations performed.
    pub splits: usize,
    /// Split pieces dropped as degenerate (thinner than the tolerance).
    pub dropped: usize,
    /// Input polygons skipped (see [`BspTree::skipped`]).
    pub skipped: usize,
}

#[derive(Clone, Debug)]
pub(super) struct Node {
    pub(super) plane: Plane,
    /// Box of every piece in the subtree.
    pub(super) bbox: Aabb,
    /// The node's pieces are `pieces[first..first + count]`, the splitter first.
    pub(super) first: u32,
    count: u32,
    pub(super) pos: u32,
    pub(super) neg: u32,
    pub(super) parent: u32,
}

#[derive(Clone, Debug)]
pub(super) struct Piece {
    pub(super) poly: Polygon,
    /// The input polygon's plane (pieces keep it: more stable than refitting a sliver).
    pub(super) plane: Plane,
    pub(super) bbox: Aabb,
    split: bool,
}

impl Piece {
    fn new(poly: Polygon, plane: Plane, split: bool) -> Piece {
        let bbox = poly.bbox().unwrap_or(Aabb::EMPTY);
        Piece {
            poly,
            plane,
            bbox,
            split,
        }
    }
}

/// A BSP tree over convex polygons.
#[derive(Clone, Debug, Default)]
pub struct BspTree {
    pub(super) nodes: Vec<Node>,
    pub(super) pieces: Vec<Piece>,
    skipped: Vec<Skipped>,
    stats: BspStats,
    pub(super) eps: f32,
    /// Inflation of boxes in the ray query: the tolerance plus the scene's rounding level.
    pub(super) margin: f32,
}

pub(super) fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Checks an input polygon; its Newell plane if it can go into the tree.
fn validate(p: &Polygon, eps: f32) -> Result<Plane, SkipReason> {
    let v = &p.vertices;
    if v.len() < 3 {
        return Err(SkipReason::TooFewVertices);
    }
    if !v.iter().all(|x| x.is_finite()) {
        return Err(SkipReason::NonFinite);
    }
    let plane = Plane::newell(v).ok_or(SkipReason::Degenerate)?;
    if !is_solid(v, eps) {
        return Err(SkipReason::Degenerate);
    }
    if !v.iter().all(|&x| plane.signed_distance(x).abs() <= eps) {
        return Err(SkipReason::NonPlanar);
    }
    for (a, b) in edges(v) {
        let Some(e) = (b - a).try_normalize() else {
            continue;
        };
        if !v.iter().all(|&x| e.cross(x - a).dot(plane.n) >= -eps) {
            return Err(SkipReason::NonConvex);
        }
    }
    Ok(plane)
}

/// The index of the splitter in `items` (non-empty).
fn choose_splitter(items: &[Piece], splitter: &Splitter, eps: f32, rng: &mut u64) -> usize {
    let Splitter::Scored {
        candidates,
        split_weight,
        ..
    } = *splitter
    else {
        return 0;
    };
    let n = items.len();
    if n <= 1 {
        return 0;
    }
    let w = if split_weight.is_nan() {
        0.5
    } else {
        split_weight.clamp(0.0, 1.0)
    };
    let k = candidates.clamp(1, n);
    let mut best = (f32::INFINITY, 0);
    for j in 0..k {
        let c = if k == n {
            j
        } else {
            (splitmix64(rng) % n as u64) as usize
        };
        let Some(cand) = items.get(c) else {
            continue;
        };
        let (mut pos, mut neg, mut splits) = (0u32, 0u32, 0u32);
        for (i, it) in items.iter().enumerate() {
            if i == c {
                continue;
            }
            match it.poly.classify(&cand.plane, eps) {
                Side::Positive => pos += 1,
                Side::Negative => neg += 1,
                Side::Coplanar => {}
                Side::Straddling => {
                    splits += 1;
                    pos += 1;
                    neg += 1;
                }
            }
        }
        let score = w * splits as f32 + (1.0 - w) * pos.abs_diff(neg) as f32;
        if score < best.0 {
            best = (score, c);
        }
    }
    best.1
}

impl BspTree {
    /// Builds with [`BuildOptions::default`] (first-polygon splitter, [`DEFAULT_EPS`]).
    pub fn new(polygons: impl IntoIterator<Item = Polygon>) -> BspTree {
        BspTree::build(polygons, &BuildOptions::default())
    }

    /// Builds the tree. Invalid polygons (see [`SkipReason`]) are left out and listed in
    /// [`BspTree::skipped`]; no polygons give an empty tree. At most `u32::MAX − 1` nodes and
    /// pieces are stored; beyond that the remaining subtrees are left out.
    pub fn build(polygons: impl IntoIterator<Item = Polygon>, options: &BuildOptions) -> BspTree {
        let eps = if options.eps.is_finite() && options.eps >= 0.0 {
            options.eps
        } else {
            DEFAULT_EPS
        };
        let mut tree = BspTree {
            eps,
            ..BspTree::default()
        };
        let mut items = Vec::new();
        for (index, poly) in polygons.into_iter().enumerate() {
            match validate(&poly, eps) {
                Ok(plane) => items.push(Piece::new(poly, plane, false)),
                Err(reason) => tree.skipped.push(Skipped {
                    index,
                    id: poly.id,
                    reason,
                }),
            }
        }
        tree.stats.input = items.len();
        tree.stats.skipped = tree.skipped.len();
        let mut rng = match options.splitter {
            Splitter::Scored { seed, .. } => seed,
            Splitter::First => 0,
        };

        // Work list of (polygons, parent, is the positive child, depth).
        let mut work = vec![(items, NONE, true, 1usize)];
        while let Some((mut items, parent, positive, depth)) = work.pop() {
            if items.is_empty() {
                continue;
            }
            let (Ok(index), Ok(first)) = (
                u32::try_from(tree.nodes.len()),
                u32::try_from(tree.pieces.len()),
            ) else {
                break;
            };
            if index == NONE || first == NONE {
                break;
            }
            let s = choose_splitter(&items, &options.splitter, eps, &mut rng);
            if s < items.len() {
                items.swap(0, s);
            }
            let mut items = items.into_iter();
            let Some(splitter) = items.next() else {
                continue;
            };
            let plane = splitter.plane;
            let (mut here, mut pos, mut neg) = (vec![splitter], Vec::new(), Vec::new());
            for it in items {
                match it.poly.classify(&plane, eps) {
                    Side::Positive => pos.push(it),
                    Side::Negative => neg.push(it),
                    Side::Coplanar => here.push(it),
                    Side::Straddling => {
                        tree.stats.splits += 1;
                        let (a, b) = it.poly.split(&plane, eps);
                        for (piece, list) in [(a, &mut pos), (b, &mut neg)] {
                            match piece {
                                Some(p) => list.push(Piece::new(p, it.plane, true)),
                                None => tree.stats.dropped += 1,
                            }
                        }
                    }
                }
            }
            let count = u32::try_from(here.len()).unwrap_or(NONE - first);
            tree.pieces.extend(here);
            tree.nodes.push(Node {
                plane,
                bbox: Aabb::EMPTY,
                first,
                count,
                pos: NONE,
                neg: NONE,
                parent,
            });
            if let Some(p) = tree.nodes.get_mut(parent as usize) {
                if positive {
                    p.pos = index;
                } else {
                    p.neg = index;
                }
            }
            tree.stats.depth = tree.stats.depth.max(depth);
            work.push((neg, index, false, depth + 1));
            work.push((pos, index, true, depth + 1));
        }

        // Children come after their parent, so one backward pass makes the boxes tight.
        for i in (0..tree.nodes.len()).rev() {
            let Some(node) = tree.nodes.get(i) else {
                continue;
            };
            let mut b = tree
                .node_pieces(node)
                .iter()
                .fold(Aabb::EMPTY, |b, p| b.merge(p.bbox));
            for c in [node.pos, node.neg] {
                if let Some(child) = tree.nodes.get(c as usize) {
                    b = b.merge(child.bbox);
                }
            }
            if let Some(node) = tree.nodes.get_mut(i) {
                node.bbox = b;
            }
        }
        let scale = tree.nodes.first().map_or(0.0, |root| {
            root.bbox.min.abs().max(root.bbox.max.abs()).max_element()
        });
        tree.margin = 2.0 * eps + 1e-6 * scale;
        tree.stats.nodes = tree.nodes.len();
        tree.stats.pieces = tree.pieces.len();
        tree.stats.split_pieces = tree.pieces.iter().filter(|p| p.split).count();
        tree
    }

    pub fn stats(&self) -> BspStats {
        self.stats
    }

    /// The tolerance the tree was built with.
    pub fn eps(&self) -> f32 {
        self.eps
    }

    /// The input polygons left out, in input order.
    pub fn skipped(&self) -> &[Skipped] {
        &self.skipped
    }

    /// Number of stored polygons (pieces).
    pub fn len(&self) -> usize {
        self.pieces.len()
    }

    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }

    /// The stored polygon with index `i` (as in [`Hit::piece`]).
    ///
    /// [`Hit::piece`]: super::Hit::piece
    pub fn piece(&self, i: u32) -> Option<&Polygon> {
        self.pieces.get(i as usize).map(|p| &p.poly)
    }

    /// Every stored polygon, in index order.
    pub fn pieces(&self) -> impl Iterator<Item = &Polygon> + '_ {
        self.pieces.iter().map(|p| &p.poly)
    }

    /// The box of every stored polygon; `None` for an empty tree.
    pub fn bbox(&self) -> Option<Aabb> {
        self.nodes.first().map(|n| n.bbox)
    }

    pub(super) fn node_pieces(&self, node: &Node) -> &[Piece] {
        let (a, n) = (node.first as usize, node.count as usize);
        self.pieces.get(a..a.saturating_add(n)).unwrap_or(&[])
    }
}

#[cfg(test)]
mod tests {
    use super::super::super::aabb::Ray;
    use super::super::polygon::edges;
    use super::super::testing::{build, eye, fan_area, ids, scene, splitter, square, v};
    use super::super::Order;
    use super::*;
    use glam::Vec3;
    use proptest::prelude::*;
    use std::collections::HashMap;

    // ---- degenerate input ----

    #[test]
    fn empty_input_gives_an_empty_tree() {
        let tree = BspTree::new(Vec::new());
        assert!(tree.is_empty() && tree.bbox().is_none());
        assert_eq!(tree.stats(), BspStats::default());
        assert_eq!(tree.back_to_front_vec(Vec3::ZERO), Some(vec![]));
        let r = Ray::new(Vec3::ZERO, Vec3::X).unwrap();
        assert_eq!(tree.first_hit(&r, f32::INFINITY), None);
        let mut out = vec![];
        tree.query_box(&Aabb::new(Vec3::splat(-9.0), Vec3::splat(9.0)), &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn one_polygon_is_one_node() {
        let tree = BspTree::new([square(Vec3::ZERO, 2, 1.0, false, 4)]);
        let s = tree.stats();
        assert_eq!((s.nodes, s.depth, s.pieces, s.splits), (1, 1, 1, 0));
        assert_eq!(ids(&tree.back_to_front_vec(Vec3::Z).unwrap()), vec![4]);
        let r = Ray::new(v(0.0, 0.0, 2.0), -Vec3::Z).unwrap();
        let h = tree.first_hit(&r, f32::INFINITY).unwrap();
        assert_eq!((h.t, h.id, h.piece), (2.0, 4, 0));
        assert_eq!(tree.bbox(), tree.piece(0).unwrap().bbox());
    }

    #[test]
    fn coplanar_and_duplicate_polygons_share_one_node() {
        let mut polys: Vec<Polygon> = (0..5)
            .map(|i| square(v(i as f32, 0.0, 1.0), 2, 0.75, i % 2 == 0, i))
            .collect();
        polys.push(polys[1].clone());
        polys.push(polys[1].clone());
        let tree = BspTree::new(polys);
        let s = tree.stats();
        assert_eq!(
            (s.nodes, s.depth, s.pieces, s.splits, s.skipped),
            (1, 1, 7, 0, 0)
        );
        let order = tree.back_to_front_vec(v(0.0, 0.0, -4.0)).unwrap();
        assert_eq!(order.len(), 7);
        // A ray through the duplicates reports the smallest id.
        let r = Ray::new(v(1.0, 0.0, 5.0), -Vec3::Z).unwrap();
        let h = tree.first_hit(&r, f32::INFINITY).unwrap();
        assert_eq!((h.t, h.id), (4.0, 1));
    }

    #[test]
    fn invalid_polygons_are_skipped_and_reported() {
        let good = square(Vec3::ZERO, 2, 1.0, false, 0);
        let input = vec![
            Polygon::new(vec![], 10),
            Polygon::new(vec![Vec3::ZERO, Vec3::X], 11),
            Polygon::new(vec![Vec3::ZERO, Vec3::X, Vec3::X * 3.0], 12),
            Polygon::new(vec![Vec3::ZERO, Vec3::X, v(f32::NAN, 1.0, 0.0)], 13),
            good.clone(),
            Polygon::new(vec![Vec3::ZERO, Vec3::X, v(0.0, 1.0, f32::INFINITY)], 14),
            // Non-planar and concave quads.
            Polygon::new(
                vec![
                    v(0.0, 0.0, 0.0),
                    v(1.0, 0.0, 0.5),
                    v(1.0, 1.0, 0.0),
                    v(0.0, 1.0, 0.5),
                ],
                15,
            ),
            Polygon::new(
                vec![
                    v(0.0, 0.0, 0.0),
                    v(2.0, 0.0, 0.0),
                    v(0.2, 0.2, 0.0),
                    v(0.0, 2.0, 0.0),
                ],
                16,
            ),
            // A pentagram: every turn convex, but it winds twice.
            Polygon::new(
                (0..5)
                    .map(|k| {
                        let a = (2 * k % 5) as f32 * std::f32::consts::TAU / 5.0;
                        v(a.cos(), a.sin(), 0.0)
                    })
                    .collect(),
                17,
            ),
            // Thinner than the tolerance.
            Polygon::new(vec![Vec3::ZERO, Vec3::X, v(0.5, 1e-5, 0.0)], 18),
        ];
        let tree = BspTree::new(input);
        use SkipReason::*;
        let got: Vec<(usize, u32, SkipReason)> = tree
            .skipped()
            .iter()
            .map(|s| (s.index, s.id, s.reason))
            .collect();
        assert_eq!(
            got,
            vec![
                (0, 10, TooFewVertices),
                (1, 11, TooFewVertices),
                (2, 12, Degenerate),
                (3, 13, NonFinite),
                (5, 14, NonFinite),
                (6, 15, NonPlanar),
                (7, 16, NonConvex),
                (8, 17, NonConvex),
                (9, 18, Degenerate),
            ]
        );
        assert_eq!(tree.stats().skipped, 9);
        assert_eq!(tree.stats().input, 1);
        assert_eq!(tree.pieces().cloned().collect::<Vec<_>>(), vec![good]);
        // All skipped: an empty tree.
        let tree = BspTree::new([Polygon::new(vec![Vec3::NAN; 4], 0)]);
        assert!(tree.is_empty() && tree.stats().skipped == 1);
    }

    // ---- testable fact 36 (ch. 10) as properties ----

    /// Structural invariants: every piece in exactly one node, pieces on their side of every
    /// ancestor plane, node boxes containing their subtree, links consistent; returns depth.
    fn check_structure(tree: &BspTree) {
        let tol = 2.0 * tree.eps + 1e-5;
        let mut owner = vec![usize::MAX; tree.pieces.len()];
        // (node, ancestors' planes with the side required, depth)
        type Frame = (u32, Vec<(Plane, f32)>, usize);
        let mut stack: Vec<Frame> = vec![];
        if !tree.nodes.is_empty() {
            stack.push((0, vec![], 1));
        }
        let mut depth = 0;
        while let Some((i, cons, d)) = stack.pop() {
            depth = depth.max(d);
            let node = &tree.nodes[i as usize];
            for k in node.first..node.first + node.count {
                assert_eq!(owner[k as usize], usize::MAX, "piece in two nodes");
                owner[k as usize] = i as usize;
                let p = &tree.pieces[k as usize];
                assert!(node.bbox.contains(&p.bbox));
                for &x in &p.poly.vertices {
                    assert!(
                        node.plane.signed_distance(x).abs() <= tol,
                        "coplanar at node"
                    );
                    for (pl, sign) in &cons {
                        assert!(pl.signed_distance(x) * sign >= -tol, "piece on wrong side");
                    }
                }
            }
            for (c, sign) in [(node.pos, 1.0), (node.neg, -1.0)] {
                if c != NONE {
                    let child = &tree.nodes[c as usize];
                    assert_eq!(child.parent, i);
                    assert!(node.bbox.contains(&child.bbox));
                    let mut cc = cons.clone();
                    cc.push((node.plane, sign));
                    stack.push((c, cc, d + 1));
                }
            }
        }
        assert!(owner.iter().all(|&o| o != usize::MAX), "piece in no node");
        assert_eq!(depth, tree.stats.depth);
        assert_eq!(tree.stats.nodes, tree.nodes.len());
        assert_eq!(tree.stats.pieces, tree.pieces.len());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Fact 36, part 2, and (a): every input polygon's pieces appear exactly once in the
        /// tree (and in a traversal), lie inside it, and their areas sum to its area.
        #[test]
        fn fact36_each_polygon_is_partitioned_into_pieces_once(
            polys in scene(), sp in splitter(), e in eye()
        ) {
            let tree = build(&polys, sp);
            check_structure(&tree);
            let skipped: Vec<u32> = tree.skipped().iter().map(|s| s.id).collect();
            prop_assert_eq!(tree.stats().input + skipped.len(), polys.len());
            let mut seen = vec![0u32; tree.len()];
            prop_assert!(tree.for_each_piece(e, Order::BackToFront, |i, _| seen[i as usize] += 1));
            prop_assert!(seen.iter().all(|&c| c == 1));
            let mut area: HashMap<u32, f32> = HashMap::new();
            for p in tree.pieces() {
                *area.entry(p.id).or_default() += fan_area(p);
                let orig = &polys[p.id as usize];
                let plane = orig.plane().unwrap();
                for &x in &p.vertices {
                    prop_assert!(plane.signed_distance(x).abs() < 1e-3);
                    for (a, b) in edges(&orig.vertices) {
                        let e = (b - a).normalize();
                        prop_assert!(e.cross(x - a).dot(plane.n) > -1e-3, "piece outside");
                    }
                }
            }
            for p in &polys {
                if skipped.contains(&p.id) {
                    prop_assert!(!area.contains_key(&p.id));
                    continue;
                }
                let (want, got) = (fan_area(p), area.get(&p.id).copied().unwrap_or(0.0));
                prop_assert!((got - want).abs() <= 1e-3 * want.max(1.0),
                    "id {}: pieces {} vs polygon {}", p.id, got, want);
            }
            let s = tree.stats();
            prop_assert_eq!(s.pieces, s.input + s.splits - s.dropped);
        }
    }

    /// (d): over many random scenes, the split-minimising score makes no more splits in total
    /// than the first-polygon splitter (greedy, so per scene it may lose; not in aggregate).
    #[test]
    fn scored_splitter_splits_less_than_first_in_aggregate() {
        let mut s = 0x00C0_FFEE_u64;
        let mut unit = || (splitmix64(&mut s) >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0;
        let (mut first, mut scored, mut balanced) = (0, 0, 0);
        for scene in 0..30u64 {
            let polys: Vec<Polygon> = (0..30)
                .map(|i| {
                    let c = Vec3::new(unit(), unit(), unit()) * 10.0;
                    let mut r = || c + Vec3::new(unit(), unit(), unit()) * 5.0;
                    Polygon::new(vec![r(), r(), r()], i)
                })
                .collect();
            let count = |sp| {
                let t = build(&polys, sp);
                check_structure(&t);
                t.stats().splits
            };
            first += count(Splitter::First);
            scored += count(Splitter::Scored {
                candidates: 8,
                split_weight: 1.0,
                seed: scene,
            });
            balanced += count(Splitter::Scored {
                candidates: 8,
                split_weight: 0.0,
                seed: scene,
            });
        }
        eprintln!("splits over 30 scenes: first {first}, scored(w=1) {scored}, w=0 {balanced}");
        assert!(scored <= first, "scored {scored} > first {first}");
    }
}
