//! Meshes (book 9.9): the book's interleaved vertex layout and the mesh
//! factories quad, box, sphere, torus and knot; OBJ loading.
//!
//! Conventions: right-handed, triangle lists, counter-clockwise front faces
//! seen from outside (normals point outward). Texture `v` grows along the
//! binormal (OpenGL/OBJ style, as in the book); `binormal = normal × tangent`
//! for the factories.

use std::f32::consts::TAU;
use std::path::{Path, PathBuf};

use glam::{Quat, Vec2, Vec3};

/// Interleaved vertex, 56 bytes (book 9.9).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Vertex {
    pub pos: [f32; 3],
    pub tex: [f32; 2],
    pub normal: [f32; 3],
    pub tangent: [f32; 3],
    pub binormal: [f32; 3],
}

impl Vertex {
    /// Size of one vertex in bytes.
    pub const STRIDE: u32 = 56;
    /// (location, byte offset, component count) of each attribute:
    /// 0 pos, 1 tex, 2 normal, 3 tangent, 4 binormal (book 9.9).
    pub const ATTRIBUTES: [(u32, u32, u32); 5] =
        [(0, 0, 3), (1, 12, 2), (2, 20, 3), (3, 32, 3), (4, 44, 3)];

    fn new(pos: Vec3, tex: Vec2, normal: Vec3, tangent: Vec3) -> Self {
        Vertex {
            pos: pos.to_array(),
            tex: tex.to_array(),
            normal: normal.to_array(),
            tangent: tangent.to_array(),
            binormal: normal.cross(tangent).to_array(),
        }
    }
}

// The layout is a GPU contract; catch accidental changes at compile time.
const _: () = assert!(std::mem::size_of::<Vertex>() == Vertex::STRIDE as usize);

/// An indexed triangle list.
#[derive(Clone, Debug, PartialEq)]
pub struct Mesh {
    pub name: String,
    pub vertices: Vec<Vertex>,
    pub indices: Vec<u32>,
}

/// A polyline drawn with `LINE_STRIP` topology: points in order (curves of ch. 11).
#[derive(Clone, Debug, PartialEq)]
pub struct LineStrip {
    pub name: String,
    pub points: Vec<Vec3>,
}

impl LineStrip {
    /// The points as bytes for a vertex buffer (12 bytes each, f32×3 at location 0).
    pub fn vertex_bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.points)
    }
}

/// Errors from loading or validating a mesh.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("{}: cannot read mesh file: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{}: invalid OBJ: {message}", path.display())]
    Obj { path: PathBuf, message: String },
    #[error("mesh '{name}' is invalid: {reason}")]
    Invalid { name: String, reason: String },
}

impl Mesh {
    /// Number of triangles in the index list.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Vertex data as raw bytes for upload.
    pub fn vertex_bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.vertices)
    }

    /// Index data (u32) as raw bytes for upload.
    pub fn index_bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.indices)
    }

    /// Axis-aligned bounding box (min, max); both zero for an empty mesh.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        if self.vertices.is_empty() {
            return (Vec3::ZERO, Vec3::ZERO);
        }
        self.vertices.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), v| {
                let p = Vec3::from(v.pos);
                (lo.min(p), hi.max(p))
            },
        )
    }

    /// A bounding sphere (centre, radius): the box's centre and the farthest vertex from it
    /// (deterministic and within 2/sqrt(3) of the smallest sphere).
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        let (lo, hi) = self.bounds();
        let c = (lo + hi) * 0.5;
        let r = self
            .vertices
            .iter()
            .map(|v| Vec3::from(v.pos).distance(c))
            .fold(0.0f32, f32::max);
        (c, r)
    }

    /// Moves and uniformly scales the mesh so that its bounding sphere becomes the sphere at
    /// `center` with `radius` (normals and tangents keep their directions). A mesh of one
    /// point only moves.
    pub fn fit_to_sphere(&mut self, center: Vec3, radius: f32) {
        let (c, r) = self.bounding_sphere();
        let k = if r > 0.0 && r.is_finite() {
            radius / r
        } else {
            1.0
        };
        for v in &mut self.vertices {
            v.pos = ((Vec3::from(v.pos) - c) * k + center).to_array();
        }
    }

    /// Turns a y-up mesh (the OBJ convention) into the book's z-up frame: a quarter turn about
    /// x, (x, y, z) -> (x, -z, y), applied to positions, normals and tangent frames.
    pub fn y_up_to_z_up(&mut self) {
        let turn = |a: [f32; 3]| [a[0], -a[2], a[1]];
        for v in &mut self.vertices {
            v.pos = turn(v.pos);
            v.normal = turn(v.normal);
            v.tangent = turn(v.tangent);
            v.binormal = turn(v.binormal);
        }
    }

    /// Checks the mesh is safe to draw: non-empty, whole triangles, indices
    /// in range and every float finite.
    pub fn validate(&self) -> Result<(), MeshError> {
        let fail = |reason: String| {
            Err(MeshError::Invalid {
                name: self.name.clone(),
                reason,
            })
        };
        if self.vertices.is_empty() || self.indices.is_empty() {
            return fail("no vertices or no indices".into());
        }
        if self.indices.len() % 3 != 0 {
            return fail(format!(
                "index count {} is not a multiple of 3",
                self.indices.len()
            ));
        }
        let n = self.vertices.len();
        if let Some(&i) = self.indices.iter().find(|&&i| i as usize >= n) {
            return fail(format!("index {i} out of range for {n} vertices"));
        }
        let floats: &[f32] = bytemuck::cast_slice(&self.vertices);
        if let Some(k) = floats.iter().position(|f| !f.is_finite()) {
            return fail(format!(
                "vertex {} has a non-finite component",
                k / (Vertex::STRIDE as usize / 4)
            ));
        }
        Ok(())
    }

    /// Unit quad [-1,1]² in the z = 0 plane, normal +z, tex 0..1.
    pub fn quad() -> Mesh {
        let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
        let vertices = corners
            .iter()
            .map(|&(x, y)| {
                Vertex::new(
                    Vec3::new(x, y, 0.0),
                    Vec2::new((x + 1.0) * 0.5, (y + 1.0) * 0.5),
                    Vec3::Z,
                    Vec3::X,
                )
            })
            .collect();
        Mesh {
            name: "quad".into(),
            vertices,
            indices: vec![0, 1, 2, 0, 2, 3],
        }
    }

    /// The book's `createBox(pos, size)`: a box from `origin` to
    /// `origin + size` (size components positive), 24 vertices so each face
    /// has its own normal, tangent frame and 0..1 texcoords.
    pub fn cube(origin: Vec3, size: Vec3) -> Mesh {
        // (normal, tangent); binormal = n × t, so (t, b, n) is right-handed
        // and the corner order below is CCW seen from outside.
        let faces = [
            (Vec3::X, Vec3::Y),
            (Vec3::NEG_X, Vec3::NEG_Y),
            (Vec3::Y, Vec3::NEG_X),
            (Vec3::NEG_Y, Vec3::X),
            (Vec3::Z, Vec3::X),
            (Vec3::NEG_Z, Vec3::NEG_X),
        ];
        let mut vertices = Vec::with_capacity(24);
        let mut indices = Vec::with_capacity(36);
        for (n, t) in faces {
            let b = n.cross(t);
            let base = vertices.len() as u32;
            let centre = Vec3::splat(0.5) + 0.5 * n;
            for (s, r) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
                let unit = centre + (s - 0.5) * t + (r - 0.5) * b;
                vertices.push(Vertex::new(origin + unit * size, Vec2::new(s, r), n, t));
            }
            indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        Mesh {
            name: "box".into(),
            vertices,
            indices,
        }
    }

    /// UV sphere centred at the origin, z up. `slices` around z (tex u),
    /// `stacks` from south to north pole (tex v). The pole rows keep one
    /// vertex per slice so texcoords stay continuous; the degenerate pole
    /// triangles are dropped, giving `2·slices·(stacks−1)` triangles.
    pub fn sphere(radius: f32, slices: u32, stacks: u32) -> Mesh {
        let slices = slices.max(3);
        let stacks = stacks.max(2);
        let mut vertices = Vec::with_capacity(((slices + 1) * (stacks + 1)) as usize);
        for j in 0..=stacks {
            // Exact poles so normals there are exactly ±z.
            let (sin_t, cos_t) = match j {
                0 => (0.0, -1.0),
                j if j == stacks => (0.0, 1.0),
                _ => (std::f32::consts::PI * (1.0 - j as f32 / stacks as f32)).sin_cos(),
            };
            for i in 0..=slices {
                // Seam column reuses angle 0 so its positions match bit for bit.
                let phi = TAU * (i % slices) as f32 / slices as f32;
                let (sin_p, cos_p) = phi.sin_cos();
                let n = Vec3::new(sin_t * cos_p, sin_t * sin_p, cos_t);
                let t = Vec3::new(-sin_p, cos_p, 0.0);
                let uv = Vec2::new(i as f32 / slices as f32, j as f32 / stacks as f32);
                vertices.push(Vertex::new(n * radius, uv, n, t));
            }
        }
        let row = slices + 1;
        let mut indices = Vec::with_capacity((6 * slices * (stacks - 1)) as usize);
        for j in 0..stacks {
            for i in 0..slices {
                let a = j * row + i;
                let (b, c, d) = (a + 1, a + row + 1, a + row);
                if j != 0 {
                    indices.extend_from_slice(&[a, b, c]);
                }
                if j != stacks - 1 {
                    indices.extend_from_slice(&[a, c, d]);
                }
            }
        }
        Mesh {
            name: "sphere".into(),
            vertices,
            indices,
        }
    }

    /// Torus with its ring in the xy plane around z: major radius `r_ring`,
    /// tube radius `r_tube`. Tex u runs along the ring, v around the tube;
    /// seam rows/columns are duplicated so texcoords wrap.
    pub fn torus(r_tube: f32, r_ring: f32, rings: u32, sides: u32) -> Mesh {
        let rings = rings.max(3);
        let sides = sides.max(3);
        let mut vertices = Vec::with_capacity(((rings + 1) * (sides + 1)) as usize);
        for i in 0..=rings {
            let (sin_p, cos_p) = (TAU * (i % rings) as f32 / rings as f32).sin_cos();
            let centre = Vec3::new(cos_p, sin_p, 0.0) * r_ring;
            let t = Vec3::new(-sin_p, cos_p, 0.0);
            for j in 0..=sides {
                let (sin_q, cos_q) = (TAU * (j % sides) as f32 / sides as f32).sin_cos();
                let n = Vec3::new(cos_q * cos_p, cos_q * sin_p, sin_q);
                let uv = Vec2::new(i as f32 / rings as f32, j as f32 / sides as f32);
                vertices.push(Vertex::new(centre + n * r_tube, uv, n, t));
            }
        }
        Mesh {
            name: "torus".into(),
            vertices,
            indices: grid_indices(rings, sides),
        }
    }

    /// Trefoil knot tube. The book calls `createKnot(1, 4, 120, 30)` but never
    /// prints it; this is ashlar's reading of that unprinted factory: a tube
    /// of radius `2·r1/r2` swept along the (2,3) torus knot
    /// `C(t) = r1·((2 + cos 3t)·cos 2t, (2 + cos 3t)·sin 2t, sin 3t)`
    /// (so (1, 4) spans about ±3.5 and fills the view from the book's eye (5,5,5)),
    /// `rings` samples along the curve and `sides` around the tube. The frame
    /// is rotation-minimizing (parallel transport) with the closing twist
    /// spread evenly so the tube closes without a seam. Tex u runs along the
    /// curve, v around the tube (seams duplicated); normals are analytic,
    /// tangent = curve direction.
    pub fn knot(r1: f32, r2: f32, rings: u32, sides: u32) -> Mesh {
        let rings = rings.max(3);
        let sides = sides.max(3);
        let tube = if r2 != 0.0 { 2.0 * r1 / r2 } else { 0.0 };
        let curve = |t: f32| {
            let (s2, c2) = (2.0 * t).sin_cos();
            let (s3, c3) = (3.0 * t).sin_cos();
            let p = Vec3::new((2.0 + c3) * c2, (2.0 + c3) * s2, s3) * r1;
            // Analytic derivative; only its direction is used.
            let d = Vec3::new(
                -3.0 * s3 * c2 - 2.0 * (2.0 + c3) * s2,
                -3.0 * s3 * s2 + 2.0 * (2.0 + c3) * c2,
                3.0 * c3,
            );
            (p, d.normalize_or(Vec3::X))
        };
        let samples: Vec<(Vec3, Vec3)> = (0..rings)
            .map(|i| curve(TAU * i as f32 / rings as f32))
            .collect();

        // Parallel-transport a normal around the closed curve.
        let t0 = samples[0].1;
        let mut normals = Vec::with_capacity(rings as usize + 1);
        normals.push(t0.any_orthonormal_vector());
        for i in 1..=rings as usize {
            let prev_t = samples[i - 1].1;
            let t = samples[i % rings as usize].1;
            let n = Quat::from_rotation_arc(prev_t, t) * normals[i - 1];
            normals.push((n - t * n.dot(t)).normalize_or(t.any_orthonormal_vector()));
        }
        // Twist left over after one lap, removed gradually along the curve.
        let end = normals[rings as usize];
        let start = normals[0];
        let twist = end.cross(start).dot(t0).atan2(end.dot(start));

        let mut vertices = Vec::with_capacity(((rings + 1) * (sides + 1)) as usize);
        for i in 0..=rings {
            let k = (i % rings) as usize;
            let (centre, t) = samples[k];
            let angle = if k == 0 {
                0.0
            } else {
                twist * k as f32 / rings as f32
            };
            let n_frame = Quat::from_axis_angle(t, angle) * normals[k];
            // n × t keeps u×v outward so CCW faces point out.
            let b_frame = n_frame.cross(t);
            for j in 0..=sides {
                let (s, c) = (TAU * (j % sides) as f32 / sides as f32).sin_cos();
                let n = (n_frame * c + b_frame * s).normalize();
                let uv = Vec2::new(i as f32 / rings as f32, j as f32 / sides as f32);
                vertices.push(Vertex::new(centre + n * tube, uv, n, t));
            }
        }
        Mesh {
            name: "knot".into(),
            vertices,
            indices: grid_indices(rings, sides),
        }
    }

    /// Loads a Wavefront OBJ file (materials ignored; at most [`MAX_OBJ_BYTES`]); see
    /// [`Mesh::from_obj_str`].
    pub fn from_obj(path: &Path) -> Result<Mesh, MeshError> {
        use std::io::Read;
        let io = |source| MeshError::Io {
            path: path.to_path_buf(),
            source,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let mut bytes = Vec::new();
        // Read one byte past the bound to tell a file of exactly the bound from a larger one
        // (the length from metadata is not trusted: a pipe or /dev/zero has none).
        file.take(MAX_OBJ_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(io)?;
        if bytes.len() as u64 > MAX_OBJ_BYTES {
            return Err(MeshError::Obj {
                path: path.to_path_buf(),
                message: format!("larger than {MAX_OBJ_BYTES} bytes"),
            });
        }
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| path.display().to_string());
        load_obj(&name, path, &bytes)
    }

    /// Parses OBJ text: faces triangulated, all objects merged into one mesh,
    /// missing normals computed, missing texcoords set to (0,0), tangents
    /// always computed.
    pub fn from_obj_str(name: &str, text: &str) -> Result<Mesh, MeshError> {
        load_obj(name, Path::new(name), text.as_bytes())
    }

    /// [`Mesh::from_obj_str`] of raw bytes (what a file holds; need not be UTF-8).
    pub fn from_obj_bytes(name: &str, bytes: &[u8]) -> Result<Mesh, MeshError> {
        load_obj(name, Path::new(name), bytes)
    }

    /// Book 9.9: each vertex normal is the normalized sum of the normals of
    /// the triangles sharing it, weighted by triangle area (the unnormalized
    /// cross product). Vertices touching no proper triangle get +z.
    pub fn compute_normals(&mut self) {
        let mut acc = vec![Vec3::ZERO; self.vertices.len()];
        for tri in self.indices.chunks_exact(3) {
            let Some([a, b, c]) = self.triangle(tri) else {
                continue;
            };
            let n = (b - a).cross(c - a);
            for &i in tri {
                acc[i as usize] += n;
            }
        }
        for (v, n) in self.vertices.iter_mut().zip(acc) {
            v.normal = n.normalize_or(Vec3::Z).to_array();
        }
    }

    /// Per-vertex tangent frames from texcoords: per-triangle dPos/dUV
    /// accumulated per vertex, Gram-Schmidt against the normal; binormal is
    /// `n × t`, negated where the UVs are mirrored. Degenerate UVs fall back
    /// to any vector perpendicular to the normal.
    pub fn compute_tangents(&mut self) {
        let mut acc_t = vec![Vec3::ZERO; self.vertices.len()];
        let mut acc_b = vec![Vec3::ZERO; self.vertices.len()];
        for tri in self.indices.chunks_exact(3) {
            let Some([p0, p1, p2]) = self.triangle(tri) else {
                continue;
            };
            let uv = |i: u32| Vec2::from(self.vertices[i as usize].tex);
            let (d1, d2) = (uv(tri[1]) - uv(tri[0]), uv(tri[2]) - uv(tri[0]));
            let det = d1.x * d2.y - d2.x * d1.y;
            if det.abs() < 1e-12 {
                continue;
            }
            let (e1, e2) = (p1 - p0, p2 - p0);
            let t = (e1 * d2.y - e2 * d1.y) / det;
            let b = (e2 * d1.x - e1 * d2.x) / det;
            if !(t.is_finite() && b.is_finite()) {
                continue;
            }
            for &i in tri {
                acc_t[i as usize] += t;
                acc_b[i as usize] += b;
            }
        }
        for ((v, t), b) in self.vertices.iter_mut().zip(acc_t).zip(acc_b) {
            let n = Vec3::from(v.normal).normalize_or(Vec3::Z);
            let t = (t - n * n.dot(t)).try_normalize();
            let (t, flip) = match t {
                Some(t) => (t, b.dot(n.cross(t)) < 0.0),
                None => (n.any_orthonormal_vector(), false),
            };
            let bn = n.cross(t);
            v.tangent = t.to_array();
            v.binormal = if flip { -bn } else { bn }.to_array();
        }
    }

    /// Corner positions of a triangle, or `None` if an index is out of range.
    fn triangle(&self, tri: &[u32]) -> Option<[Vec3; 3]> {
        let p = |i: u32| self.vertices.get(i as usize).map(|v| Vec3::from(v.pos));
        Some([p(*tri.first()?)?, p(*tri.get(1)?)?, p(*tri.get(2)?)?])
    }
}

/// Indices for a `(nu+1)·(nv+1)` vertex grid laid out u-major; CCW when
/// ∂P/∂u × ∂P/∂v points outward.
fn grid_indices(nu: u32, nv: u32) -> Vec<u32> {
    let row = nv + 1;
    let mut indices = Vec::with_capacity((6 * nu * nv) as usize);
    for i in 0..nu {
        for j in 0..nv {
            let a = i * row + j;
            let (b, c, d) = (a + row, a + row + 1, a + 1);
            indices.extend_from_slice(&[a, b, c, a, c, d]);
        }
    }
    indices
}

/// Largest OBJ file read.
pub const MAX_OBJ_BYTES: u64 = 256 << 20;

fn load_obj(name: &str, path: &Path, bytes: &[u8]) -> Result<Mesh, MeshError> {
    let obj_err = |message: String| MeshError::Obj {
        path: path.to_path_buf(),
        message,
    };
    // tobj accepts a face of fewer than three vertices silently (it rendered as nothing).
    for (n, line) in bytes.split(|&b| b == b'\n').enumerate() {
        let line = String::from_utf8_lossy(line);
        let mut tokens = line.split_whitespace();
        if tokens.next() == Some("f") {
            let k = tokens.take_while(|t| !t.starts_with('#')).count();
            if k < 3 {
                return Err(obj_err(format!(
                    "line {}: a face needs at least 3 vertices, this one has {k}",
                    n + 1
                )));
            }
        }
    }
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let mut reader = std::io::Cursor::new(bytes);
    // Materials are not used; an mtllib line must not make loading fail.
    let loader = |_: &Path| -> tobj::MTLLoadResult { Ok(Default::default()) };
    // tobj does unchecked index arithmetic on some hostile relative indices
    // (overflow panics in debug builds); turn that into an error too.
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        tobj::load_obj_buf(&mut reader, &options, loader)
    }))
    .map_err(|_| obj_err("face indices out of range".into()))?;
    let (models, _materials) = result.map_err(|e| obj_err(e.to_string()))?;

    let mut mesh = Mesh {
        name: name.to_string(),
        vertices: Vec::new(),
        indices: Vec::new(),
    };
    for model in &models {
        let part = obj_part(&model.mesh).map_err(|m| obj_err(format!("'{}': {m}", model.name)))?;
        let base =
            u32::try_from(mesh.vertices.len()).map_err(|_| obj_err("too many vertices".into()))?;
        mesh.indices.extend(part.indices.iter().map(|&i| i + base));
        mesh.vertices.extend(part.vertices);
    }
    if mesh.triangle_count() == 0 {
        return Err(obj_err("no triangles".into()));
    }
    mesh.compute_tangents();
    mesh.validate().map_err(|e| match e {
        MeshError::Invalid { reason, .. } => obj_err(reason),
        other => other,
    })?;
    Ok(mesh)
}

/// Converts one tobj model into a mesh with valid indices and normals.
fn obj_part(m: &tobj::Mesh) -> Result<Mesh, String> {
    if m.positions.len() % 3 != 0 {
        return Err("truncated vertex positions".into());
    }
    let n = m.positions.len() / 3;
    if m.indices.len() % 3 != 0 {
        return Err("face list is not made of triangles".into());
    }
    if let Some(&i) = m.indices.iter().find(|&&i| i as usize >= n) {
        return Err(format!("face index {i} out of range for {n} vertices"));
    }
    // Attribute arrays that do not cover every vertex are treated as absent.
    let has_tex = m.texcoords.len() == 2 * n;
    let has_normals = m.normals.len() == 3 * n;
    let mut good_normals = has_normals;
    let vertices = (0..n)
        .map(|i| {
            let pos = [
                m.positions[3 * i],
                m.positions[3 * i + 1],
                m.positions[3 * i + 2],
            ];
            let tex = if has_tex {
                [m.texcoords[2 * i], m.texcoords[2 * i + 1]]
            } else {
                [0.0; 2]
            };
            let mut normal = [0.0; 3];
            if has_normals {
                let raw = Vec3::new(m.normals[3 * i], m.normals[3 * i + 1], m.normals[3 * i + 2]);
                match raw.try_normalize() {
                    Some(v) => normal = v.to_array(),
                    None => good_normals = false,
                }
            }
            Vertex {
                pos,
                tex,
                normal,
                ..Default::default()
            }
        })
        .collect();
    let mut part = Mesh {
        name: String::new(),
        vertices,
        indices: m.indices.clone(),
    };
    if !good_normals {
        part.compute_normals();
    }
    Ok(part)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_face_of_fewer_than_three_vertices_is_an_error() {
        let v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        for (text, line) in [
            (format!("{v}f 1 2 3\nf 1 2\n"), 5),
            (format!("{v}f 1 2\n"), 4),
            (format!("{v}f 1 # 2 3\n"), 4),
        ] {
            let e = Mesh::from_obj_str("t.obj", &text).unwrap_err().to_string();
            assert!(
                e.contains(&format!("line {line}")) && e.contains("at least 3"),
                "{e}"
            );
        }
        assert!(Mesh::from_obj_str("t.obj", &format!("{v}f 1 2 3\n")).is_ok());
    }
    use std::collections::HashMap;

    fn vec(a: [f32; 3]) -> Vec3 {
        Vec3::from(a)
    }

    fn check_frames(m: &Mesh) {
        for (k, v) in m.vertices.iter().enumerate() {
            let (n, t, b) = (vec(v.normal), vec(v.tangent), vec(v.binormal));
            assert!((n.length() - 1.0).abs() < 1e-4, "{} normal {k}", m.name);
            assert!((t.length() - 1.0).abs() < 1e-4, "{} tangent {k}", m.name);
            assert!((b.length() - 1.0).abs() < 1e-4, "{} binormal {k}", m.name);
            assert!(n.dot(t).abs() < 1e-4, "{} t.n {k}", m.name);
            assert!(n.dot(b).abs() < 1e-4, "{} b.n {k}", m.name);
        }
    }

    /// Every triangle's geometric normal agrees with its vertex normals.
    fn check_winding(m: &Mesh) {
        for tri in m.indices.chunks_exact(3) {
            let [a, b, c] = m.triangle(tri).unwrap();
            let g = (b - a).cross(c - a);
            assert!(g.length() > 0.0, "{} degenerate triangle {tri:?}", m.name);
            for &i in tri {
                let n = vec(m.vertices[i as usize].normal);
                assert!(g.normalize().dot(n) > 0.0, "{} winding {tri:?}", m.name);
            }
        }
    }

    /// Closed: every edge (seam vertices welded by position) used by exactly
    /// two triangles, once in each direction.
    fn check_closed(m: &Mesh) {
        let key = |i: u32| {
            let p = vec(m.vertices[i as usize].pos) * 1e4;
            (p.x.round() as i64, p.y.round() as i64, p.z.round() as i64)
        };
        let mut ids = HashMap::new();
        let weld: Vec<usize> = (0..m.vertices.len() as u32)
            .map(|i| {
                let n = ids.len();
                *ids.entry(key(i)).or_insert(n)
            })
            .collect();
        let mut edges: HashMap<(usize, usize), i32> = HashMap::new();
        for tri in m.indices.chunks_exact(3) {
            for k in 0..3 {
                let (a, b) = (weld[tri[k] as usize], weld[tri[(k + 1) % 3] as usize]);
                assert_ne!(a, b, "{} collapsed edge", m.name);
                *edges.entry((a, b)).or_default() += 1;
            }
        }
        for (&(a, b), &count) in &edges {
            assert_eq!(count, 1, "{} directed edge used {count} times", m.name);
            assert_eq!(edges.get(&(b, a)), Some(&1), "{} open edge", m.name);
        }
    }

    #[test]
    fn vertex_layout() {
        assert_eq!(Vertex::STRIDE as usize, std::mem::size_of::<Vertex>());
        assert_eq!(std::mem::offset_of!(Vertex, tex), 12);
        assert_eq!(std::mem::offset_of!(Vertex, normal), 20);
        assert_eq!(std::mem::offset_of!(Vertex, tangent), 32);
        assert_eq!(std::mem::offset_of!(Vertex, binormal), 44);
        let ends: Vec<u32> = Vertex::ATTRIBUTES.iter().map(|a| a.1 + 4 * a.2).collect();
        assert_eq!(ends.last(), Some(&Vertex::STRIDE));
        let q = Mesh::quad();
        assert_eq!(q.vertex_bytes().len(), 4 * 56);
        assert_eq!(q.index_bytes().len(), 6 * 4);
    }

    #[test]
    fn quad() {
        let q = Mesh::quad();
        assert_eq!((q.vertices.len(), q.triangle_count()), (4, 2));
        q.validate().unwrap();
        check_frames(&q);
        check_winding(&q);
        assert_eq!(
            q.bounds(),
            (Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0))
        );
    }

    #[test]
    fn cube() {
        let origin = Vec3::new(1.0, -2.0, 0.5);
        let size = Vec3::new(2.0, 3.0, 4.0);
        let c = Mesh::cube(origin, size);
        assert_eq!((c.vertices.len(), c.triangle_count()), (24, 12));
        c.validate().unwrap();
        check_frames(&c);
        check_winding(&c);
        check_closed(&c);
        assert_eq!(c.bounds(), (origin, origin + size));
        let centre = origin + size * 0.5;
        for v in &c.vertices {
            assert!((vec(v.pos) - centre).dot(vec(v.normal)) > 0.0);
            assert!(v.tex.iter().all(|&x| x == 0.0 || x == 1.0));
        }
    }

    #[test]
    fn sphere() {
        let s = Mesh::sphere(2.0, 16, 8);
        assert_eq!(s.vertices.len(), 17 * 9);
        assert_eq!(s.triangle_count(), 2 * 16 * 7);
        s.validate().unwrap();
        check_frames(&s);
        check_winding(&s);
        check_closed(&s);
        for v in &s.vertices {
            let (p, n) = (vec(v.pos), vec(v.normal));
            assert!((p.length() - 2.0).abs() < 1e-5);
            assert!(p.normalize().dot(n) > 0.9999);
        }
    }

    #[test]
    fn torus() {
        let (r, big) = (0.5, 2.0);
        let t = Mesh::torus(r, big, 24, 12);
        assert_eq!(t.vertices.len(), 25 * 13);
        assert_eq!(t.triangle_count(), 2 * 24 * 12);
        t.validate().unwrap();
        check_frames(&t);
        check_winding(&t);
        check_closed(&t);
        for v in &t.vertices {
            let p = vec(v.pos);
            let centre = Vec3::new(p.x, p.y, 0.0).normalize() * big;
            let d = p - centre;
            assert!((d.length() - r).abs() < 1e-5);
            assert!(d.normalize().dot(vec(v.normal)) > 0.9999);
        }
        let (lo, hi) = t.bounds();
        assert!((hi - Vec3::new(2.5, 2.5, 0.5)).abs().max_element() < 1e-5);
        assert!((lo + Vec3::new(2.5, 2.5, 0.5)).abs().max_element() < 1e-5);
        // Seam duplicates wrap the texcoords to exactly 1.
        assert_eq!(t.vertices.last().unwrap().tex, [1.0, 1.0]);
    }

    #[test]
    fn knot() {
        let (rings, sides) = (120, 30);
        let k = Mesh::knot(1.0, 4.0, rings, sides);
        assert_eq!(k.vertices.len(), 121 * 31);
        assert_eq!(k.triangle_count(), 2 * 120 * 30);
        k.validate().unwrap();
        check_frames(&k);
        check_winding(&k);
        check_closed(&k);
        let (lo, hi) = k.bounds();
        assert!(
            lo.min_element() > -3.6 && hi.max_element() < 3.6,
            "{lo} {hi}"
        );
        assert!(hi.x > 3.4, "extent about 3.5, got {hi}");
        for (idx, v) in k.vertices.iter().enumerate() {
            let i = idx / (sides as usize + 1) % rings as usize;
            let t = TAU * i as f32 / rings as f32;
            let (s2, c2) = (2.0 * t).sin_cos();
            let (s3, c3) = (3.0 * t).sin_cos();
            let c = Vec3::new((2.0 + c3) * c2, (2.0 + c3) * s2, s3);
            let d = vec(v.pos) - c;
            assert!((d.length() - 0.5).abs() < 1e-4);
            assert!(d.normalize().dot(vec(v.normal)) > 0.9999);
        }
        // Adjacent rings differ by a small rotation only: no twist jump at the seam.
        for i in 0..rings as usize {
            let a = vec(k.vertices[i * (sides as usize + 1)].normal);
            let b = vec(k.vertices[(i + 1) * (sides as usize + 1)].normal);
            assert!(a.dot(b) > 0.9, "frame jump at ring {i}");
        }
    }

    const CUBE_OBJ: &str = "\
# unit cube, no normals
o cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
";

    #[test]
    fn framing_moves_the_bounding_sphere_and_keeps_directions() {
        let mut m = Mesh::cube(Vec3::new(10.0, -5.0, 3.0), Vec3::new(2.0, 4.0, 6.0));
        let normals: Vec<[f32; 3]> = m.vertices.iter().map(|v| v.normal).collect();
        let (c0, r0) = m.bounding_sphere();
        assert!(c0.distance(Vec3::new(11.0, -3.0, 6.0)) < 1e-5, "{c0}");
        assert!((r0 - (1.0f32 + 4.0 + 9.0).sqrt()).abs() < 1e-5, "{r0}");
        m.fit_to_sphere(Vec3::new(0.0, 1.0, 0.0), 2.0);
        let (c, r) = m.bounding_sphere();
        assert!(
            c.distance(Vec3::Y) < 1e-5 && (r - 2.0).abs() < 1e-5,
            "{c} {r}"
        );
        let after: Vec<[f32; 3]> = m.vertices.iter().map(|v| v.normal).collect();
        assert_eq!(normals, after);
        // Shape kept: the box's proportions 2:4:6.
        let (lo, hi) = m.bounds();
        let e = hi - lo;
        assert!(
            (e.y / e.x - 2.0).abs() < 1e-4 && (e.z / e.x - 3.0).abs() < 1e-4,
            "{e}"
        );
    }

    #[test]
    fn y_up_becomes_z_up_as_a_rotation() {
        let mut m = Mesh::cube(Vec3::ZERO, Vec3::ONE);
        m.vertices[0].pos = [1.0, 2.0, 3.0];
        m.vertices[0].normal = [0.0, 1.0, 0.0];
        let before = m.clone();
        m.y_up_to_z_up();
        assert_eq!(m.vertices[0].pos, [1.0, -3.0, 2.0]);
        assert_eq!(m.vertices[0].normal, [0.0, 0.0, 1.0], "y up is now z up");
        // A rotation: lengths and the handedness of every tangent frame are kept.
        for (a, b) in before.vertices.iter().zip(&m.vertices) {
            let frame = |v: &Vertex| {
                Vec3::from(v.tangent)
                    .cross(Vec3::from(v.binormal))
                    .dot(Vec3::from(v.normal))
            };
            assert!((frame(a) - frame(b)).abs() < 1e-5);
            assert!((Vec3::from(a.pos).length() - Vec3::from(b.pos).length()).abs() < 1e-5);
        }
    }

    #[test]
    fn obj_cube() {
        let m = Mesh::from_obj_str("cube.obj", CUBE_OBJ).unwrap();
        assert_eq!(m.triangle_count(), 12);
        assert_eq!(m.vertices.len(), 8);
        m.validate().unwrap();
        check_frames(&m);
        check_winding(&m);
        for v in &m.vertices {
            let out = vec(v.pos) - Vec3::splat(0.5);
            // Area weighting over the triangulation skews corners off the diagonal.
            assert!(out.normalize().dot(vec(v.normal)) > 0.5);
            assert_eq!(v.tex, [0.0, 0.0]);
        }
    }

    #[test]
    fn obj_with_normals_texcoords_and_two_objects() {
        let text = "mtllib missing.mtl\no a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n\
                    vn 0 0 2\nusemtl stone\nf 1/1/1 2/2/1 3/3/1\n\
                    o b\nv 0 0 1\nv 1 0 1\nv 0 1 1\nf 4/1 5/2 6/3\n";
        let m = Mesh::from_obj_str("two", text).unwrap();
        assert_eq!(m.triangle_count(), 2);
        assert_eq!(m.vertices.len(), 6);
        m.validate().unwrap();
        check_frames(&m);
        for v in &m.vertices {
            assert_eq!(v.normal, [0.0, 0.0, 1.0]);
            assert!((vec(v.tangent) - Vec3::X).length() < 1e-5);
            assert!((vec(v.binormal) - Vec3::Y).length() < 1e-5);
        }
    }

    #[test]
    fn obj_errors_not_panics() {
        let bad = [
            ("range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n"),
            ("garbage", "this is not an obj file\n\u{1}\u{2}"),
            ("empty", ""),
            ("points", "v 0 0 0\np 1\n"),
            ("nan", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
            ("badnum", "v 0 0 x\nf 1 1 1\n"),
            ("relative", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -7\n"),
            (
                "hugetex",
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-9 2/1 3/1\n",
            ),
            ("zero", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"),
        ];
        for (name, text) in bad {
            let err = Mesh::from_obj_str(name, text);
            assert!(err.is_err(), "{name} should fail");
            let msg = err.unwrap_err().to_string();
            assert!(msg.starts_with(name) && !msg.contains('\n'), "{msg}");
        }
    }

    #[test]
    fn obj_missing_file() {
        let err = Mesh::from_obj(Path::new("/nonexistent/ashlar.obj")).unwrap_err();
        assert!(matches!(err, MeshError::Io { .. }));
        assert!(err.to_string().contains("ashlar.obj"));
    }

    #[test]
    fn validate_rejects_bad_meshes() {
        let mut m = Mesh::quad();
        m.indices.push(7);
        assert!(m.validate().is_err());
        m.indices.truncate(6);
        m.indices[0] = 4;
        assert!(m.validate().is_err());
        let mut m = Mesh::quad();
        m.vertices[2].tangent[1] = f32::NAN;
        assert!(m.validate().is_err());
        let empty = Mesh {
            name: "e".into(),
            vertices: vec![],
            indices: vec![],
        };
        assert!(empty.validate().is_err());
        assert_eq!(empty.bounds(), (Vec3::ZERO, Vec3::ZERO));
    }

    #[test]
    fn recomputed_frames_match_factories() {
        for orig in [
            Mesh::torus(0.5, 2.0, 32, 16),
            Mesh::cube(Vec3::ZERO, Vec3::ONE),
        ] {
            let mut m = orig.clone();
            for v in &mut m.vertices {
                v.normal = [0.0; 3];
                v.tangent = [0.0; 3];
                v.binormal = [0.0; 3];
            }
            m.compute_normals();
            m.compute_tangents();
            check_frames(&m);
            for (a, b) in m.vertices.iter().zip(&orig.vertices) {
                if orig.name == "torus" {
                    // Seam vertices only see one side; interior ones agree closely.
                    assert!(vec(a.normal).dot(vec(b.normal)) > 0.9);
                } else {
                    // Box faces share no vertices, so face normals come back.
                    assert!(vec(a.normal).dot(vec(b.normal)) > 0.9999);
                }
                assert!(vec(a.tangent).dot(vec(b.tangent)) > 0.9, "{}", orig.name);
                assert!(vec(a.binormal).dot(vec(b.binormal)) > 0.9, "{}", orig.name);
            }
        }
    }

    #[test]
    fn compute_skips_out_of_range_indices() {
        let mut m = Mesh::quad();
        m.indices.extend_from_slice(&[0, 1, 1000]);
        m.compute_normals();
        m.compute_tangents();
        check_frames(&m);
    }
}
