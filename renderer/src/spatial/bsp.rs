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
use glam::Vec3;

use super::aabb::{Aabb, Ray};

/// Default distance tolerance (scene units) of [`Polygon::classify`] and the build: a vertex
/// closer than this to a plane counts as on it. Suits scenes of extent ~1–1000; scale it with
/// the scene.
pub const DEFAULT_EPS: f32 = 1e-4;

/// A Newell normal shorter than this fraction of the squared box diagonal is rounding noise
/// (the vertices are collinear).
const COLLINEAR_REL: f32 = 1e-6;

/// Relative slack of the ray query's pruning tests, so that rounding never prunes a real hit.
const T_SLACK: f32 = 1e-5;

/// "No node" in child and parent links.
const NONE: u32 = u32::MAX;

/// The plane `(p, n) + d = 0` with unit `n`; [`Plane::signed_distance`] is positive on the
/// side `n` points to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub n: Vec3,
    pub d: f32,
}

impl Plane {
    /// The plane through `p` with normal direction `n` (any length); `None` for a zero or
    /// non-finite normal or a non-finite point.
    pub fn from_point_normal(p: Vec3, n: Vec3) -> Option<Plane> {
        let n = n.try_normalize()?;
        let d = -n.dot(p);
        (p.is_finite() && d.is_finite()).then_some(Plane { n, d })
    }

    /// The best-fit plane of a polygon by Newell's method (robust for slightly non-planar
    /// input), through the vertex average. The normal follows the winding (counter-clockwise
    /// seen from the positive side). `None` for fewer than 3 vertices, a non-finite vertex, or
    /// collinear vertices.
    pub fn newell(vertices: &[Vec3]) -> Option<Plane> {
        let (n2, c) = newell_raw(vertices)?;
        Plane::from_point_normal(c, n2)
    }

    pub fn signed_distance(&self, p: Vec3) -> f32 {
        self.n.dot(p) + self.d
    }
}

/// Twice the area vector (Newell) of a polygon and its vertex average; `None` for fewer than
/// 3 or non-finite vertices, or a vector that is rounding noise. Computed about the average so
/// that polygons far from the origin keep their precision.
fn newell_raw(vertices: &[Vec3]) -> Option<(Vec3, Vec3)> {
    if vertices.len() < 3 || !vertices.iter().all(|v| v.is_finite()) {
        return None;
    }
    let c = vertices.iter().copied().sum::<Vec3>() / vertices.len() as f32;
    let mut n = Vec3::ZERO;
    for (a, b) in edges(vertices) {
        let (a, b) = (a - c, b - c);
        n += Vec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    let diag2 = Aabb::from_points(vertices)?.extent().length_squared();
    (n.is_finite() && c.is_finite() && n.length() > COLLINEAR_REL * diag2).then_some((n, c))
}

/// The edges `(v[i], v[i+1])` of a closed polygon, the last one back to `v[0]`.
fn edges(v: &[Vec3]) -> impl Iterator<Item = (Vec3, Vec3)> + '_ {
    v.iter().copied().zip(v.iter().copied().cycle().skip(1))
}

/// Where a polygon lies relative to a plane, within a tolerance `eps`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// Some vertex farther than `eps` on the positive side, none on the negative side.
    Positive,
    Negative,
    /// Every vertex within `eps` of the plane.
    Coplanar,
    /// Vertices farther than `eps` on both sides: the polygon must be split.
    Straddling,
}

/// A convex polygon, planar within tolerance, with the id of the input polygon it is (or is a
/// piece of).
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    pub vertices: Vec<Vec3>,
    pub id: u32,
}

impl Polygon {
    pub fn new(vertices: Vec<Vec3>, id: u32) -> Polygon {
        Polygon { vertices, id }
    }

    /// Newell's plane, see [`Plane::newell`].
    pub fn plane(&self) -> Option<Plane> {
        Plane::newell(&self.vertices)
    }

    /// The area (half the Newell vector's length); 0 for a polygon without a plane.
    pub fn area(&self) -> f32 {
        newell_raw(&self.vertices).map_or(0.0, |(n, _)| 0.5 * n.length())
    }

    /// `None` for no vertices or a non-finite one.
    pub fn bbox(&self) -> Option<Aabb> {
        Aabb::from_points(&self.vertices)
    }

    /// Classifies the vertices by signed distance; a vertex whose distance is NaN counts as
    /// on the plane.
    pub fn classify(&self, plane: &Plane, eps: f32) -> Side {
        let (mut pos, mut neg) = (false, false);
        for &v in &self.vertices {
            let s = plane.signed_distance(v);
            pos |= s > eps;
            neg |= s < -eps;
        }
        match (pos, neg) {
            (true, true) => Side::Straddling,
            (true, false) => Side::Positive,
            (false, true) => Side::Negative,
            (false, false) => Side::Coplanar,
        }
    }

    /// The pieces of the polygon on the positive and the negative side of `plane`.
    ///
    /// A straddling polygon is cut: vertices within `eps` of the plane go to both pieces, edges
    /// crossing from one side to the other are cut at the plane. A piece with fewer than 3
    /// vertices or thinner than `eps` is dropped (`None`). A polygon that does not straddle comes
    /// back whole on its side; a coplanar one on the positive side (as the book files it).
    pub fn split(&self, plane: &Plane, eps: f32) -> (Option<Polygon>, Option<Polygon>) {
        match self.classify(plane, eps) {
            Side::Positive | Side::Coplanar => return (Some(self.clone()), None),
            Side::Negative => return (None, Some(self.clone())),
            Side::Straddling => {}
        }
        let cap = self.vertices.len() + 2;
        let (mut pos, mut neg) = (Vec::with_capacity(cap), Vec::with_capacity(cap));
        for (a, b) in edges(&self.vertices) {
            let (sa, sb) = (plane.signed_distance(a), plane.signed_distance(b));
            if sa > eps {
                pos.push(a);
            } else if sa < -eps {
                neg.push(a);
            } else {
                pos.push(a);
                neg.push(a);
            }
            if (sa > eps && sb < -eps) || (sa < -eps && sb > eps) {
                let x = a + (b - a) * (sa / (sa - sb));
                pos.push(x);
                neg.push(x);
            }
        }
        let keep = |v: Vec<Vec3>| is_solid(&v, eps).then(|| Polygon::new(v, self.id));
        (keep(pos), keep(neg))
    }

    /// The exact ray–convex-polygon test: the `t ∈ [0, t_max]` where the ray meets the
    /// polygon's plane inside the polygon (edges included). `None` on a miss, for a ray
    /// parallel to the plane (edge-on polygons are not hit), or a polygon without a plane.
    pub fn intersect_ray(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        ray_hit(&self.vertices, &self.plane()?, ray, t_max)
    }
}

/// True for 3+ vertices spanning a polygon wider than `eps` (area > ½·eps·box diagonal).
fn is_solid(v: &[Vec3], eps: f32) -> bool {
    let Some((n, _)) = newell_raw(v) else {
        return false;
    };
    let diag = Aabb::from_points(v).map_or(0.0, |b| b.extent().length());
    n.length() > eps * diag
}

fn ray_hit(v: &[Vec3], plane: &Plane, ray: &Ray, t_max: f32) -> Option<f32> {
    let k = plane.n.dot(ray.dir);
    if k == 0.0 || !k.is_finite() {
        return None;
    }
    let t = -plane.signed_distance(ray.origin) / k;
    if !(0.0..=t_max).contains(&t) {
        return None;
    }
    let p = ray.at(t);
    edges(v)
        .all(|(a, b)| (b - a).cross(p - a).dot(plane.n) >= 0.0)
        .then_some(t)
}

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

/// Traversal order relative to an eye point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// Painter's order: farther polygons first.
    BackToFront,
    /// The exact reverse of [`Order::BackToFront`].
    FrontToBack,
}

/// A ray query's answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub t: f32,
    /// The input polygon's id.
    pub id: u32,
    /// The index of the piece hit (see [`BspTree::piece`]).
    pub piece: u32,
}

#[derive(Clone, Debug)]
struct Node {
    plane: Plane,
    /// Box of every piece in the subtree.
    bbox: Aabb,
    /// The node's pieces are `pieces[first..first + count]`, the splitter first.
    first: u32,
    count: u32,
    pos: u32,
    neg: u32,
    parent: u32,
}

#[derive(Clone, Debug)]
struct Piece {
    poly: Polygon,
    /// The input polygon's plane (pieces keep it: more stable than refitting a sliver).
    plane: Plane,
    bbox: Aabb,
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
    nodes: Vec<Node>,
    pieces: Vec<Piece>,
    skipped: Vec<Skipped>,
    stats: BspStats,
    eps: f32,
    /// Inflation of boxes in the ray query: the tolerance plus the scene's rounding level.
    margin: f32,
}

fn splitmix64(state: &mut u64) -> u64 {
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

    fn node_pieces(&self, node: &Node) -> &[Piece] {
        let (a, n) = (node.first as usize, node.count as usize);
        self.pieces.get(a..a.saturating_add(n)).unwrap_or(&[])
    }

    /// Visits every stored polygon once, with its piece index, in the given order relative to
    /// `eye`. False (and nothing visited) for a non-finite eye.
    pub fn for_each_piece<'a>(
        &'a self,
        eye: Vec3,
        order: Order,
        visit: impl FnMut(u32, &'a Polygon),
    ) -> bool {
        if !eye.is_finite() {
            return false;
        }
        self.walk(&mut Painter {
            eye,
            front_to_back: order == Order::FrontToBack,
            visit,
        });
        true
    }

    /// Painter's order for an observer at `eye` (farther first); false for a non-finite eye.
    pub fn back_to_front<'a>(&'a self, eye: Vec3, mut visit: impl FnMut(&'a Polygon)) -> bool {
        self.for_each_piece(eye, Order::BackToFront, |_, p| visit(p))
    }

    /// Nearer first; the exact reverse of [`BspTree::back_to_front`].
    pub fn front_to_back<'a>(&'a self, eye: Vec3, mut visit: impl FnMut(&'a Polygon)) -> bool {
        self.for_each_piece(eye, Order::FrontToBack, |_, p| visit(p))
    }

    /// [`BspTree::back_to_front`] collected; `None` for a non-finite eye.
    pub fn back_to_front_vec(&self, eye: Vec3) -> Option<Vec<&Polygon>> {
        let mut out = Vec::with_capacity(self.pieces.len());
        self.back_to_front(eye, |p| out.push(p)).then_some(out)
    }

    /// [`BspTree::front_to_back`] collected; `None` for a non-finite eye.
    pub fn front_to_back_vec(&self, eye: Vec3) -> Option<Vec<&Polygon>> {
        let mut out = Vec::with_capacity(self.pieces.len());
        self.front_to_back(eye, |p| out.push(p)).then_some(out)
    }

    /// The nearest polygon the ray hits at `t ≤ t_max` (exact ray–polygon test; on equal `t`
    /// the smaller id, then the smaller piece index), as [`SpatialIndex::first_hit`] defines
    /// it. Walks front to back from the ray origin, skipping subtrees whose box the ray misses
    /// before the best hit and far half-spaces that begin beyond it. `None` for a negative or
    /// NaN `t_max`.
    ///
    /// [`SpatialIndex::first_hit`]: super::query::SpatialIndex::first_hit
    pub fn first_hit(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        if t_max.is_nan() || t_max < 0.0 {
            return None;
        }
        let mut w = RayWalk {
            ray,
            t_max,
            best: None,
            margin: self.margin,
            cut: 2.0 * self.eps + self.margin,
        };
        self.walk(&mut w);
        w.best
    }

    /// Appends the ids of the input polygons with a stored piece whose box overlaps `b`
    /// (closed intervals), each once, sorted.
    pub fn query_box(&self, b: &Aabb, out: &mut Vec<u32>) {
        let start = out.len();
        self.walk(&mut BoxWalk {
            b,
            visit: |_: u32, p: &Polygon| out.push(p.id),
        });
        let Some(tail) = out.get_mut(start..) else {
            return;
        };
        tail.sort_unstable();
        let mut kept = 0;
        for r in 0..tail.len() {
            let v = tail[r];
            if kept == 0 || tail[kept - 1] != v {
                tail[kept] = v;
                kept += 1;
            }
        }
        out.truncate(start + kept);
    }

    /// Appends the indices of the stored pieces whose box overlaps `b`, each once.
    pub fn query_box_pieces(&self, b: &Aabb, out: &mut Vec<u32>) {
        self.walk(&mut BoxWalk {
            b,
            visit: |i: u32, _: &Polygon| out.push(i),
        });
    }

    /// In-order walk without recursion or stack, following parent links. At each node the
    /// walker picks which child comes first and may skip either child.
    // ERRATUM (10.6): the book's traverseBspTree recurses without passing the observer and
    // visitor and never checks for empty children; here empty children are skipped.
    fn walk<'a, W: Walker<'a>>(&'a self, w: &mut W) {
        let Some(root) = self.nodes.first() else {
            return;
        };
        if !w.enter(None, root, false) {
            return;
        }
        let (mut cur, mut from) = (0u32, NONE);
        // Each node is reached at most three times: from its parent and from each child.
        let mut budget = self.nodes.len().saturating_mul(3).saturating_add(3);
        while let Some(node) = self.nodes.get(cur as usize) {
            if budget == 0 {
                return;
            }
            budget -= 1;
            let (first, second) = if w.positive_first(node) {
                (node.pos, node.neg)
            } else {
                (node.neg, node.pos)
            };
            let back_from_first = from != NONE && from == first;
            let back_from_second = from != NONE && from == second;
            let mut next = NONE;
            if !back_from_first && !back_from_second {
                if let Some(c) = self.nodes.get(first as usize) {
                    if w.enter(Some(node), c, false) {
                        next = first;
                    }
                }
            }
            if next == NONE && !back_from_second {
                w.visit(node.first, self.node_pieces(node));
                if let Some(c) = self.nodes.get(second as usize) {
                    if w.enter(Some(node), c, true) {
                        next = second;
                    }
                }
            }
            from = cur;
            cur = if next == NONE { node.parent } else { next };
        }
    }
}

/// The per-query part of [`BspTree::walk`].
trait Walker<'a> {
    /// Whether the positive child of `node` is walked before the negative one.
    fn positive_first(&mut self, node: &Node) -> bool;
    /// Whether to descend into `child` (the root has no parent; `second`: walked after the
    /// parent's own polygons).
    fn enter(&mut self, parent: Option<&Node>, child: &Node, second: bool) -> bool;
    /// A node's own polygons; `first` is the piece index of `pieces[0]`.
    fn visit(&mut self, first: u32, pieces: &'a [Piece]);
}

struct Painter<F> {
    eye: Vec3,
    front_to_back: bool,
    visit: F,
}

impl<'a, F: FnMut(u32, &'a Polygon)> Walker<'a> for Painter<F> {
    fn positive_first(&mut self, node: &Node) -> bool {
        // Back to front: the half-space without the eye first.
        let eye_positive = node.plane.signed_distance(self.eye) > 0.0;
        eye_positive == self.front_to_back
    }
    fn enter(&mut self, _: Option<&Node>, _: &Node, _: bool) -> bool {
        true
    }
    fn visit(&mut self, first: u32, pieces: &'a [Piece]) {
        let index = |k: usize| first.wrapping_add(k as u32);
        if self.front_to_back {
            for (k, p) in pieces.iter().enumerate().rev() {
                (self.visit)(index(k), &p.poly);
            }
        } else {
            for (k, p) in pieces.iter().enumerate() {
                (self.visit)(index(k), &p.poly);
            }
        }
    }
}

struct BoxWalk<'b, F> {
    b: &'b Aabb,
    visit: F,
}

impl<'a, F: FnMut(u32, &'a Polygon)> Walker<'a> for BoxWalk<'_, F> {
    fn positive_first(&mut self, _: &Node) -> bool {
        true
    }
    fn enter(&mut self, _: Option<&Node>, child: &Node, _: bool) -> bool {
        child.bbox.overlaps(self.b)
    }
    fn visit(&mut self, first: u32, pieces: &'a [Piece]) {
        for (i, p) in (first..).zip(pieces) {
            if p.bbox.overlaps(self.b) {
                (self.visit)(i, &p.poly);
            }
        }
    }
}

struct RayWalk<'r> {
    ray: &'r Ray,
    t_max: f32,
    best: Option<Hit>,
    margin: f32,
    /// Pieces of a far subtree lie within this distance of their half-space.
    cut: f32,
}

impl RayWalk<'_> {
    /// The pruning limit: the best `t` so far, with slack for rounding.
    fn limit(&self) -> f32 {
        let t = self.best.map_or(self.t_max, |h| h.t);
        t + t.abs() * T_SLACK
    }

    fn box_entered(&self, b: &Aabb) -> bool {
        let m = Vec3::splat(self.margin);
        let grown = Aabb {
            min: b.min - m,
            max: b.max + m,
        };
        grown.ray_interval(self.ray, self.limit()).is_some()
    }
}

impl<'a> Walker<'a> for RayWalk<'_> {
    fn positive_first(&mut self, node: &Node) -> bool {
        node.plane.signed_distance(self.ray.origin) >= 0.0
    }

    fn enter(&mut self, parent: Option<&Node>, child: &Node, second: bool) -> bool {
        if !self.box_entered(&child.bbox) {
            return false;
        }
        let (true, Some(p)) = (second, parent) else {
            return true;
        };
        // The far half-space: reachable only if the ray heads into it, and only from t_far on.
        let (s0, k) = (
            p.plane.signed_distance(self.ray.origin),
            p.plane.n.dot(self.ray.dir),
        );
        let t_far = if s0 > self.cut {
            if k.is_nan() || k >= 0.0 {
                return false;
            }
            (s0 - self.cut) / -k
        } else if s0 < -self.cut {
            if k.is_nan() || k <= 0.0 {
                return false;
            }
            (-self.cut - s0) / k
        } else {
            return true;
        };
        self.best.is_none() || self.limit() >= t_far
    }

    fn visit(&mut self, first: u32, pieces: &'a [Piece]) {
        for (i, p) in (first..).zip(pieces) {
            if !self.box_entered(&p.bbox) {
                continue;
            }
            let Some(t) = ray_hit(&p.poly.vertices, &p.plane, self.ray, self.t_max) else {
                continue;
            };
            let cand = Hit {
                t,
                id: p.poly.id,
                piece: i,
            };
            let better = match self.best {
                None => true,
                Some(b) => t < b.t || (t == b.t && (cand.id, cand.piece) < (b.id, b.piece)),
            };
            if better {
                self.best = Some(cand);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use std::collections::HashMap;

    fn v(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z)
    }

    /// An axis-aligned square of half-size `h` centred at `c`, normal ±`axis` by `flip`.
    fn square(c: Vec3, axis: usize, h: f32, flip: bool, id: u32) -> Polygon {
        let (u, w) = match axis {
            0 => (Vec3::Y, Vec3::Z),
            1 => (Vec3::Z, Vec3::X),
            _ => (Vec3::X, Vec3::Y),
        };
        let mut vs = vec![
            c + (-u - w) * h,
            c + (u - w) * h,
            c + (u + w) * h,
            c + (-u + w) * h,
        ];
        if flip {
            vs.reverse();
        }
        Polygon::new(vs, id)
    }

    /// Independent area: fan of triangles.
    fn fan_area(p: &Polygon) -> f32 {
        let Some(&a) = p.vertices.first() else {
            return 0.0;
        };
        p.vertices
            .windows(2)
            .skip(1)
            .map(|w| 0.5 * (w[0] - a).cross(w[1] - a).length())
            .sum()
    }

    /// Independent ray test: Möller–Trumbore over the polygon's triangle fan.
    fn mt_hit(p: &Polygon, o: Vec3, d: Vec3) -> Option<f32> {
        let &a = p.vertices.first()?;
        let mut best: Option<f32> = None;
        for w in p.vertices.windows(2).skip(1) {
            let (e1, e2) = (w[0] - a, w[1] - a);
            let q = d.cross(e2);
            let det = e1.dot(q);
            if det.abs() < 1e-12 {
                continue;
            }
            let s = o - a;
            let u = s.dot(q) / det;
            let r = s.cross(e1);
            let vv = d.dot(r) / det;
            let t = e2.dot(r) / det;
            if u >= 0.0 && vv >= 0.0 && u + vv <= 1.0 && t >= 0.0 {
                best = Some(best.map_or(t, |b: f32| b.min(t)));
            }
        }
        best
    }

    fn ids(order: &[&Polygon]) -> Vec<u32> {
        order.iter().map(|p| p.id).collect()
    }

    fn position(order: &[&Polygon], id: u32) -> usize {
        order.iter().position(|p| p.id == id).unwrap()
    }

    // ---- fact 37 (ch. 8) ----

    #[test]
    fn fact37_eye_half_space_is_drawn_last() {
        for flip in [false, true] {
            for with_splitter in [true, false] {
                let mut polys = Vec::new();
                if with_splitter {
                    polys.push(square(v(0.0, 0.0, 0.0), 0, 1.0, flip, 9));
                }
                polys.push(square(v(-1.0, 0.0, 0.0), 0, 1.0, flip, 0)); // A
                polys.push(square(v(1.0, 0.0, 0.0), 0, 1.0, flip, 1)); // B
                let tree = BspTree::new(polys);
                let o = tree.back_to_front_vec(v(5.0, 0.0, 0.0)).unwrap();
                assert!(position(&o, 0) < position(&o, 1), "eye +5: A then B");
                let o = tree.back_to_front_vec(v(-5.0, 0.0, 0.0)).unwrap();
                assert!(position(&o, 1) < position(&o, 0), "eye −5: B then A");
                if with_splitter {
                    let o = tree.back_to_front_vec(v(5.0, 0.3, 0.1)).unwrap();
                    assert_eq!(ids(&o), vec![0, 9, 1]);
                }
            }
        }
    }

    #[test]
    fn eye_on_splitter_takes_positive_subtree_first_and_front_to_back_reverses() {
        let polys = vec![
            square(Vec3::ZERO, 0, 1.0, false, 9), // normal +x
            square(v(-1.0, 0.0, 0.0), 0, 1.0, false, 0),
            square(v(1.0, 0.0, 0.0), 0, 1.0, false, 1),
        ];
        let tree = BspTree::new(polys);
        let o = tree.back_to_front_vec(v(0.0, 3.0, 0.0)).unwrap();
        assert_eq!(ids(&o), vec![1, 9, 0]);
        for eye in [v(0.0, 3.0, 0.0), v(5.0, 0.0, 0.0), v(-2.0, 1.0, 1.0)] {
            let mut b = tree.back_to_front_vec(eye).unwrap();
            b.reverse();
            assert_eq!(ids(&b), ids(&tree.front_to_back_vec(eye).unwrap()));
        }
    }

    // ---- planes, classification, splitting ----

    #[test]
    fn newell_plane_follows_winding_and_rejects_degenerate_polygons() {
        let sq = square(v(0.0, 0.0, 2.0), 2, 1.0, false, 0);
        let p = sq.plane().unwrap();
        assert!((p.n - Vec3::Z).length() < 1e-6 && (p.d + 2.0).abs() < 1e-6);
        assert!((sq.area() - 4.0).abs() < 1e-5);
        let p = square(v(0.0, 0.0, 2.0), 2, 1.0, true, 0).plane().unwrap();
        assert!((p.n + Vec3::Z).length() < 1e-6 && (p.d - 2.0).abs() < 1e-6);
        // A slightly non-planar quad still gets a unit normal close to the mean one.
        let q = [
            v(0.0, 0.0, 0.0),
            v(1.0, 0.0, 0.01),
            v(1.0, 1.0, 0.0),
            v(0.0, 1.0, 0.01),
        ];
        let p = Plane::newell(&q).unwrap();
        assert!((p.n.length() - 1.0).abs() < 1e-6 && p.n.z > 0.999);
        // Far from the origin.
        let far: Vec<Vec3> = sq.vertices.iter().map(|&x| x + v(1e4, -1e4, 0.0)).collect();
        assert!(Plane::newell(&far).unwrap().n.z > 0.9999);
        assert_eq!(Plane::newell(&[Vec3::ZERO, Vec3::X]), None);
        assert_eq!(Plane::newell(&[Vec3::ZERO, Vec3::X, Vec3::X * 2.0]), None);
        let c = [v(0.1, 0.2, 0.3), v(0.2, 0.4, 0.6), v(0.7, 1.4, 2.1)];
        assert_eq!(Plane::newell(&c), None);
        assert_eq!(Plane::newell(&[Vec3::NAN, Vec3::X, Vec3::Y]), None);
        assert_eq!(Plane::from_point_normal(Vec3::ZERO, Vec3::ZERO), None);
        assert_eq!(Polygon::new(vec![Vec3::NAN; 3], 0).area(), 0.0);
    }

    #[test]
    fn straddling_square_splits_into_pieces_whose_areas_sum_to_the_square() {
        let sq = square(Vec3::ZERO, 2, 1.0, false, 7); // [−1, 1]² at z = 0
        let plane = Plane::from_point_normal(v(0.3, 0.0, 0.0), Vec3::X).unwrap();
        assert_eq!(sq.classify(&plane, DEFAULT_EPS), Side::Straddling);
        let (p, n) = sq.split(&plane, DEFAULT_EPS);
        let (p, n) = (p.unwrap(), n.unwrap());
        assert_eq!((p.id, n.id), (7, 7));
        assert!((fan_area(&p) - 0.7 * 2.0).abs() < 1e-5);
        assert!((fan_area(&n) - 1.3 * 2.0).abs() < 1e-5);
        assert!((fan_area(&p) + fan_area(&n) - fan_area(&sq)).abs() < 1e-5);
        assert!(p.vertices.iter().all(|&x| x.x >= 0.3 - 1e-6));
        assert!(n.vertices.iter().all(|&x| x.x <= 0.3 + 1e-6));
        assert_eq!(p.classify(&plane, DEFAULT_EPS), Side::Positive);
        assert_eq!(n.classify(&plane, DEFAULT_EPS), Side::Negative);
        // Both pieces keep the square's winding.
        assert!(p.plane().unwrap().n.z > 0.99 && n.plane().unwrap().n.z > 0.99);
    }

    #[test]
    fn polygon_touching_the_plane_at_a_vertex_or_edge_is_not_split() {
        let plane = Plane::from_point_normal(Vec3::ZERO, Vec3::X).unwrap();
        let eps = DEFAULT_EPS;
        let vertex = Polygon::new(
            vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0)],
            0,
        );
        let edge = Polygon::new(
            vec![v(0.0, 0.0, 0.0), v(-1.0, 1.0, 0.0), v(0.0, 1.0, 0.0)],
            1,
        );
        // A vertex just inside the tolerance on the other side still only touches.
        let near = Polygon::new(
            vec![v(-0.5 * eps, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0)],
            2,
        );
        assert_eq!(vertex.classify(&plane, eps), Side::Positive);
        assert_eq!(edge.classify(&plane, eps), Side::Negative);
        assert_eq!(near.classify(&plane, eps), Side::Positive);
        assert_eq!(vertex.split(&plane, eps), (Some(vertex.clone()), None));
        assert_eq!(edge.split(&plane, eps), (None, Some(edge.clone())));
        let on = square(Vec3::ZERO, 0, 1.0, false, 3);
        assert_eq!(on.classify(&plane, eps), Side::Coplanar);
        // In a tree, none of them is split.
        let splitter = square(Vec3::ZERO, 0, 5.0, false, 9);
        let tree = BspTree::new([splitter, vertex, edge, near]);
        assert_eq!(tree.stats().splits, 0);
        assert_eq!(tree.len(), 4);
    }

    #[test]
    fn sliver_pieces_are_dropped() {
        let tri = Polygon::new(
            vec![v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0)],
            0,
        );
        let eps = 1e-3;
        // The corner (1, 0) within eps of the plane: touching, not split.
        let plane = Plane::from_point_normal(v(0.9995, 0.0, 0.0), Vec3::X).unwrap();
        assert_eq!(tri.classify(&plane, eps), Side::Negative);
        // The corner 1.2·eps beyond the plane: the corner piece (legs 1.2·eps, width
        // 1.2·eps/√2 < eps) is dropped, the rest kept.
        let plane = Plane::from_point_normal(v(0.9988, 0.0, 0.0), Vec3::X).unwrap();
        assert_eq!(tri.classify(&plane, eps), Side::Straddling);
        let (p, n) = tri.split(&plane, eps);
        assert!(p.is_none(), "sliver dropped");
        assert!((fan_area(&n.unwrap()) - 0.5).abs() < 1e-5);
        // With a finer tolerance both pieces are kept.
        let (p, n) = tri.split(&plane, 1e-4);
        assert!(p.is_some() && n.is_some());
        let tree = BspTree::build(
            [
                Polygon::new(
                    vec![
                        v(0.9988, -1.0, -1.0),
                        v(0.9988, 1.0, -1.0),
                        v(0.9988, 0.0, 1.0),
                    ],
                    1,
                ),
                tri,
            ],
            &BuildOptions {
                splitter: Splitter::First,
                eps,
            },
        );
        let s = tree.stats();
        assert_eq!(
            (s.splits, s.dropped, s.pieces, s.split_pieces),
            (1, 1, 2, 1)
        );
    }

    #[test]
    fn exact_ray_polygon_test() {
        let sq = square(Vec3::ZERO, 2, 1.0, false, 0);
        let r = Ray::new(v(0.5, 0.5, 3.0), -Vec3::Z).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), Some(3.0));
        assert_eq!(sq.intersect_ray(&r, 2.0), None);
        // From behind: both sides count.
        let r = Ray::new(v(0.5, 0.5, -3.0), Vec3::Z * 2.0).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), Some(1.5));
        let r = Ray::new(v(1.5, 0.5, 3.0), -Vec3::Z).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), None);
        // On the edge: closed.
        let r = Ray::new(v(1.0, 0.0, 3.0), -Vec3::Z).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), Some(3.0));
        // Parallel, in the plane: edge-on, no hit.
        let r = Ray::new(v(-3.0, 0.0, 0.0), Vec3::X).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), None);
        // Pointing away.
        let r = Ray::new(v(0.0, 0.0, 3.0), Vec3::Z).unwrap();
        assert_eq!(sq.intersect_ray(&r, f32::INFINITY), None);
    }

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

    #[test]
    fn non_finite_queries_give_explicit_answers() {
        let tree = BspTree::new([square(Vec3::ZERO, 2, 1.0, false, 0)]);
        assert_eq!(tree.back_to_front_vec(Vec3::NAN), None);
        assert_eq!(tree.front_to_back_vec(v(f32::INFINITY, 0.0, 0.0)), None);
        assert!(!tree.back_to_front(Vec3::NAN, |_| panic!("visited")));
        let r = Ray::new(v(0.0, 0.0, 2.0), -Vec3::Z).unwrap();
        assert_eq!(tree.first_hit(&r, f32::NAN), None);
        assert_eq!(tree.first_hit(&r, -1.0), None);
        assert!(tree.first_hit(&r, 2.0).is_some());
        let mut out = vec![];
        tree.query_box(&Aabb::EMPTY, &mut out);
        tree.query_box(&Aabb::new(Vec3::NAN, Vec3::ONE), &mut out);
        assert!(out.is_empty());
        // Bad options fall back to the defaults.
        let opts = BuildOptions {
            splitter: Splitter::Scored {
                candidates: 0,
                split_weight: f32::NAN,
                seed: 1,
            },
            eps: f32::NAN,
        };
        let tree = BspTree::build([square(Vec3::ZERO, 2, 1.0, false, 0)], &opts);
        assert_eq!((tree.eps(), tree.len()), (DEFAULT_EPS, 1));
    }

    #[test]
    fn deep_degenerate_tree_is_walked_without_recursion() {
        // Parallel squares in input order: the first-polygon splitter makes a chain.
        let n = 3000;
        let polys: Vec<Polygon> = (0..n)
            .map(|i| square(v(0.0, 0.0, i as f32), 2, 1.0, false, i))
            .collect();
        let tree = BspTree::new(polys);
        assert_eq!(tree.stats().depth, n as usize);
        let o = tree.back_to_front_vec(v(0.0, 0.0, -10.0)).unwrap();
        assert_eq!(ids(&o), (0..n).rev().collect::<Vec<_>>());
        let r = Ray::new(v(0.1, 0.1, 1e4), -Vec3::Z).unwrap();
        assert_eq!(tree.first_hit(&r, f32::INFINITY).unwrap().id, n - 1);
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

    fn vec3(r: f32) -> impl Strategy<Value = Vec3> {
        (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    /// 5–40 random triangles in [−15, 15]³; about one in ten is flattened onto z = 0 (so
    /// coplanar sets occur) and one in ten duplicates its predecessor.
    fn scene() -> impl Strategy<Value = Vec<Polygon>> {
        prop::collection::vec(
            (vec3(10.0), vec3(5.0), vec3(5.0), vec3(5.0), 0u8..10),
            5..=40,
        )
        .prop_map(|tris| {
            let mut out: Vec<Polygon> = Vec::new();
            for (i, (c, a, b, d, kind)) in tris.into_iter().enumerate() {
                let mut vs = vec![c + a, c + b, c + d];
                if kind == 0 {
                    vs.iter_mut().for_each(|p| p.z = 0.0);
                }
                if let (1, Some(prev)) = (kind, out.last()) {
                    vs = prev.vertices.clone();
                }
                out.push(Polygon::new(vs, i as u32));
            }
            out
        })
    }

    fn splitter() -> impl Strategy<Value = Splitter> {
        prop_oneof![
            Just(Splitter::First),
            (1usize..12, 0.0f32..=1.0, any::<u64>()).prop_map(|(c, w, s)| Splitter::Scored {
                candidates: c,
                split_weight: w,
                seed: s,
            }),
        ]
    }

    fn eye() -> impl Strategy<Value = Vec3> {
        prop_oneof![
            4 => vec3(18.0),
            1 => (-18.0f32..18.0, -18.0f32..18.0).prop_map(|(x, y)| Vec3::new(x, y, 0.0)),
        ]
    }

    /// Pseudo-random unit directions.
    fn directions(seed: u64, n: usize) -> Vec<Vec3> {
        let mut s = seed;
        let mut unit = || (splitmix64(&mut s) >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0;
        let mut out = vec![];
        while out.len() < n {
            let d = Vec3::new(unit(), unit(), unit());
            if d.length() > 0.1 && d.length() <= 1.0 {
                out.push(d.normalize());
            }
        }
        out
    }

    fn build(polys: &[Polygon], splitter: Splitter) -> BspTree {
        BspTree::build(
            polys.iter().cloned(),
            &BuildOptions {
                splitter,
                eps: DEFAULT_EPS,
            },
        )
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

        /// Fact 36, part 1, and (b): the back-to-front order is a painter's order, checked by
        /// independent ray casts from the eye: a piece hit nearer along some ray is emitted
        /// after the farther one.
        #[test]
        fn fact36_back_to_front_is_a_painters_order(
            polys in scene(), sp in splitter(), e in eye(), seed in any::<u64>()
        ) {
            let tree = build(&polys, sp);
            let mut rank = vec![usize::MAX; tree.len()];
            let mut k = 0;
            tree.for_each_piece(e, Order::BackToFront, |i, _| { rank[i as usize] = k; k += 1; });
            let mut ftb = vec![];
            tree.for_each_piece(e, Order::FrontToBack, |i, _| ftb.push(i));
            prop_assert!(ftb.iter().rev().enumerate().all(|(k, &i)| rank[i as usize] == k));
            let margin = 1e-3;
            let mut hits: Vec<(f32, usize)> = vec![];
            for d in directions(seed, 64) {
                hits.clear();
                hits.extend(tree.pieces().enumerate().filter_map(|(i, p)| {
                    mt_hit(p, e, d).filter(|&t| t > margin).map(|t| (t, i))
                }));
                hits.sort_by(|a, b| a.0.total_cmp(&b.0));
                for (j, &(tn, near)) in hits.iter().enumerate() {
                    for &(tf, far) in &hits[j + 1..] {
                        if tf - tn > margin {
                            prop_assert!(rank[near] > rank[far],
                                "piece {} (t {}) occludes {} (t {}) but is drawn first",
                                near, tn, far, tf);
                        }
                    }
                }
            }
        }

        /// (c): the ray query equals a brute-force nearest hit over the input polygons
        /// (independent Möller–Trumbore test), and the box queries equal brute force.
        #[test]
        fn ray_and_box_queries_equal_brute_force(
            polys in scene(), sp in splitter(), seed in any::<u64>(),
            origins in prop::collection::vec(vec3(20.0), 16),
            t_max in prop_oneof![Just(f32::INFINITY), 0.0f32..30.0],
            boxes in prop::collection::vec((vec3(15.0), vec3(6.0)), 8),
        ) {
            let tree = build(&polys, sp);
            let valid: Vec<&Polygon> = polys.iter()
                .filter(|p| !tree.skipped().iter().any(|s| s.id == p.id)).collect();
            for (o, d) in origins.iter().zip(directions(seed, origins.len())) {
                let ray = Ray::new(*o, d).unwrap();
                let hit_of = |p: &Polygon| mt_hit(p, *o, d).filter(|&t| t <= t_max);
                let want = valid.iter()
                    .filter_map(|p| hit_of(p).map(|t| (t, p.id)))
                    .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                let got = tree.first_hit(&ray, t_max);
                match (got, want) {
                    (None, None) => {}
                    (Some(g), Some((t, _))) => {
                        let tol = 1e-3 * (1.0 + t);
                        prop_assert!((g.t - t).abs() <= tol, "t {} vs brute force {}", g.t, t);
                        // On (near) ties the id may differ; it must be hit there too.
                        let own = hit_of(&polys[g.id as usize]);
                        prop_assert!(own.is_some_and(|ot| (ot - g.t).abs() <= tol));
                        prop_assert_eq!(tree.piece(g.piece).map(|p| p.id), Some(g.id));
                    }
                    (g, w) => prop_assert!(false, "bsp {:?} vs brute force {:?}", g, w),
                }
            }
            for (c, e) in boxes {
                let b = Aabb::new(c, c + e);
                let mut want_pieces: Vec<u32> = tree.pieces.iter().enumerate()
                    .filter(|(_, p)| p.bbox.overlaps(&b)).map(|(i, _)| i as u32).collect();
                let mut want_ids: Vec<u32> = want_pieces.iter()
                    .map(|&i| tree.pieces[i as usize].poly.id).collect();
                want_ids.sort_unstable();
                want_ids.dedup();
                let mut got = vec![99];
                tree.query_box(&b, &mut got);
                prop_assert_eq!(got.remove(0), 99);
                prop_assert_eq!(got, want_ids);
                let mut got = vec![];
                tree.query_box_pieces(&b, &mut got);
                got.sort_unstable();
                want_pieces.sort_unstable();
                prop_assert_eq!(got, want_pieces);
            }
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
