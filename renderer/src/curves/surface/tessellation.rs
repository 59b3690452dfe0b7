//! Tessellation of surfaces into [`Mesh`] triangle lists: oriented triangles, vertex frames and
//! texcoords, collapsed edges and poles handled without NaN.
use glam::{DVec2, DVec3, Vec3};

use super::{Surface, SurfaceError};
use crate::mesh::{Mesh, Vertex};

/// Tessellates `s` into a `(nu+1)·(nv+1)` vertex grid (u-major) with CCW triangles whose
/// front faces point along p_u × p_v; see [`tessellate_with`].
pub fn tessellate(s: &dyn Surface, nu: usize, nv: usize, name: &str) -> Result<Mesh, SurfaceError> {
    tessellate_with(s, nu, nv, name, false)
}

/// Tessellation with optional `flip` (normals −p_u × p_v, winding reversed). Texcoords are the
/// normalized (u, v), tangent the normalized p_u (orthogonalised against the normal), binormal
/// = normal × tangent. Zero-area triangles (collapsed patch edges, poles) are dropped, so a
/// regular surface gives 2·nu·nv triangles. Where the normal is undefined it is taken just
/// inside the domain, else from the adjacent triangles: never NaN.
pub fn tessellate_with(
    s: &dyn Surface,
    nu: usize,
    nv: usize,
    name: &str,
    flip: bool,
) -> Result<Mesh, SurfaceError> {
    let mut mesh = Mesh {
        name: name.to_string(),
        vertices: Vec::new(),
        indices: Vec::new(),
    };
    append_tessellation(&mut mesh, s, nu, nv, flip)?;
    if mesh.indices.is_empty() {
        return Err(SurfaceError::NoTriangles);
    }
    Ok(mesh)
}

/// Tessellates every patch `nu × nv` (with `flip`) into one mesh (vertices not shared across
/// patch seams). Fully degenerate patches contribute no triangles.
pub fn tessellate_patches<S: Surface>(
    patches: &[S],
    nu: usize,
    nv: usize,
    name: &str,
    flip: bool,
) -> Result<Mesh, SurfaceError> {
    let mut mesh = Mesh {
        name: name.to_string(),
        vertices: Vec::new(),
        indices: Vec::new(),
    };
    for p in patches {
        append_tessellation(&mut mesh, p, nu, nv, flip)?;
    }
    if mesh.indices.is_empty() {
        return Err(SurfaceError::NoTriangles);
    }
    Ok(mesh)
}

/// Parameter of sample i of n on [a, b], hitting b exactly.
fn sample(a: f64, b: f64, i: usize, n: usize) -> f64 {
    if i == n {
        b
    } else {
        a + (b - a) * (i as f64 / n as f64)
    }
}

/// The normal slightly inside the domain (toward its centre), for non-regular points.
fn nudged_normal(s: &dyn Surface, u: f64, v: f64) -> Option<DVec3> {
    let ((u0, u1), (v0, v1)) = s.domain();
    let (du, dv) = (
        if u < 0.5 * (u0 + u1) { 1.0 } else { -1.0 } * (u1 - u0),
        if v < 0.5 * (v0 + v1) { 1.0 } else { -1.0 } * (v1 - v0),
    );
    [1e-6, 1e-4, 1e-2]
        .iter()
        .find_map(|h| s.normal(u + h * du, v + h * dv))
}

fn append_tessellation(
    mesh: &mut Mesh,
    s: &dyn Surface,
    nu: usize,
    nv: usize,
    flip: bool,
) -> Result<(), SurfaceError> {
    if nu == 0 || nv == 0 {
        return Err(SurfaceError::ZeroSegments);
    }
    let too_many = SurfaceError::TooManyVertices { nu, nv };
    let count = (nu + 1).checked_mul(nv + 1).ok_or(too_many.clone())?;
    let base = mesh.vertices.len();
    if base
        .checked_add(count)
        .map_or(true, |t| t > u32::MAX as usize)
    {
        return Err(too_many);
    }
    let ((u0, u1), (v0, v1)) = s.domain();
    let row = nv + 1;
    let mut jets = Vec::with_capacity(count);
    for i in 0..=nu {
        let u = sample(u0, u1, i, nu);
        for j in 0..=nv {
            let v = sample(v0, v1, j, nv);
            let jet = s.jet(u, v);
            if !jet.p.is_finite() {
                return Err(SurfaceError::NonFiniteSample { u, v });
            }
            jets.push((u, v, jet));
        }
    }
    // Triangles in p_u × p_v orientation; face normals feed the last-resort vertex normal.
    let mut face_acc = vec![DVec3::ZERO; count];
    let mut tris = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let a = i * row + j;
            let (b, c, d) = (a + row, a + row + 1, a + 1);
            for t in [[a, b, c], [a, c, d]] {
                let [pa, pb, pc] = t.map(|k| jets[k].2.p);
                let n = (pb - pa).cross(pc - pa);
                let scale = (pb - pa).length_squared()
                    + (pc - pa).length_squared()
                    + (pc - pb).length_squared();
                if n.length() <= 1e-12 * scale || scale == 0.0 {
                    continue;
                }
                for k in t {
                    face_acc[k] += n;
                }
                tris.push(t);
            }
        }
    }
    let sign = if flip { -1.0 } else { 1.0 };
    for (k, &(u, v, jet)) in jets.iter().enumerate() {
        let n = jet
            .normal()
            .or_else(|| nudged_normal(s, u, v))
            .or_else(|| face_acc[k].try_normalize())
            .unwrap_or(DVec3::Z)
            * sign;
        let t = (jet.pu - n * n.dot(jet.pu))
            .try_normalize()
            .filter(|_| jet.pu.length() > 1e-9 * jet.pv.length())
            .or_else(|| (jet.pv.cross(n) * sign).try_normalize())
            .unwrap_or_else(|| n.any_orthonormal_vector());
        let tex = DVec2::new(
            if u1 > u0 { (u - u0) / (u1 - u0) } else { 0.0 },
            if v1 > v0 { (v - v0) / (v1 - v0) } else { 0.0 },
        );
        let (n32, t32) = (n.as_vec3(), t.as_vec3());
        mesh.vertices.push(Vertex {
            pos: jet.p.as_vec3().to_array(),
            tex: tex.as_vec2().to_array(),
            normal: n32.to_array(),
            tangent: t32.to_array(),
            binormal: n32.cross(t32).normalize_or(Vec3::ZERO).to_array(),
        });
    }
    for [a, b, c] in tris {
        let [a, b, c] = [a, b, c].map(|k| (base + k) as u32);
        if flip {
            mesh.indices.extend_from_slice(&[a, c, b]);
        } else {
            mesh.indices.extend_from_slice(&[a, b, c]);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::testing::{nurbs_sphere, pseudo_random_grid, sphere};
    use super::super::{BezierPatch, FnProfile, ProfileJet, Revolution};
    use super::*;
    use std::f64::consts::PI;

    /// Every triangle's winding normal agrees with its vertex normals; counts are as documented.
    fn check_orientation(mesh: &Mesh) {
        mesh.validate().unwrap();
        for tri in mesh.indices.chunks_exact(3) {
            let p = |k: u32| Vec3::from(mesh.vertices[k as usize].pos).as_dvec3();
            let face = (p(tri[1]) - p(tri[0])).cross(p(tri[2]) - p(tri[0]));
            let avg: DVec3 = tri
                .iter()
                .map(|&k| Vec3::from(mesh.vertices[k as usize].normal).as_dvec3())
                .sum();
            assert!(
                face.dot(avg) > 0.0,
                "triangle {tri:?} winds against its normals"
            );
        }
        for v in &mesh.vertices {
            let (n, t, b) = (
                Vec3::from(v.normal),
                Vec3::from(v.tangent),
                Vec3::from(v.binormal),
            );
            assert!((n.length() - 1.0).abs() < 1e-5 && (t.length() - 1.0).abs() < 1e-5);
            assert!(n.dot(t).abs() < 1e-5 && (b - n.cross(t)).length() < 1e-5);
            assert!(v.tex.iter().all(|x| (0.0..=1.0).contains(x)));
        }
    }

    #[test]
    fn tessellation_counts_orientation_and_frames() {
        let g = pseudo_random_grid(4, 4, 31);
        let s = BezierPatch::new(g).unwrap();
        let m = tessellate(&s, 5, 7, "patch").unwrap();
        assert_eq!(m.name, "patch");
        assert_eq!(m.vertices.len(), 6 * 8);
        assert_eq!(m.triangle_count(), 2 * 5 * 7);
        check_orientation(&m);
        // Vertex (i, j) is p(i/nu, j/nv), texcoords (i/nu, j/nv), tangent along p_u.
        let v = m.vertices[2 * 8 + 3];
        assert!((Vec3::from(v.pos).as_dvec3() - s.position(0.4, 3.0 / 7.0)).length() < 1e-6);
        assert!((v.tex[0] - 0.4).abs() < 1e-7 && (v.tex[1] - 3.0 / 7.0).abs() < 1e-7);
        let pu = s.p_u(0.4, 3.0 / 7.0).normalize().as_vec3();
        assert!(Vec3::from(v.tangent).dot(pu) > 0.999);
        // Flipping reverses normals and winding.
        let f = tessellate_with(&s, 5, 7, "flipped", true).unwrap();
        check_orientation(&f);
        assert_eq!(
            Vec3::from(f.vertices[10].normal),
            -Vec3::from(m.vertices[10].normal)
        );
        assert_eq!(f.indices[..3], [m.indices[0], m.indices[2], m.indices[1]]);
        // Errors.
        assert_eq!(tessellate(&s, 0, 3, "x"), Err(SurfaceError::ZeroSegments));
        let point = BezierPatch::new(vec![vec![DVec3::ONE; 2]; 2]).unwrap();
        assert_eq!(
            tessellate(&point, 2, 2, "x"),
            Err(SurfaceError::NoTriangles)
        );
        assert!(matches!(
            tessellate(&s, usize::MAX / 2, 4, "x"),
            Err(SurfaceError::TooManyVertices { .. })
        ));
    }

    #[test]
    fn tessellated_sphere_has_outward_normals_and_no_nan_at_poles() {
        let s = sphere(2.0);
        let m = tessellate(&s, 12, 24, "sphere").unwrap();
        assert_eq!(m.vertices.len(), 13 * 25);
        // The pole rows collapse: their 2·24 triangles are dropped.
        assert_eq!(m.triangle_count(), 2 * 12 * 24 - 2 * 24);
        check_orientation(&m);
        for v in &m.vertices {
            let (p, n) = (Vec3::from(v.pos), Vec3::from(v.normal));
            assert!(n.dot(p.normalize()) > 0.9999, "normal {n} at {p}");
        }
        // NURBS sphere: also outward, also no NaN at its poles.
        let m = tessellate(&nurbs_sphere(1.0), 8, 16, "nurbs").unwrap();
        check_orientation(&m);
        for v in &m.vertices {
            assert!(Vec3::from(v.normal).dot(Vec3::from(v.pos)) > 0.999);
        }
        // Several patches into one mesh: the four quarter patches of a cone.
        let quarter = |k: usize| {
            let f = |u: f64| ProfileJet {
                phi: u,
                psi: 1.0 - u,
                dphi: 1.0,
                dpsi: -1.0,
                ..Default::default()
            };
            let a = k as f64 * PI / 2.0;
            Revolution::new(
                FnProfile {
                    domain: (0.0, 1.0),
                    f,
                },
                (a, a + PI / 2.0),
            )
            .unwrap()
        };
        let parts: Vec<_> = (0..4).map(quarter).collect();
        let m = tessellate_patches(&parts, 3, 4, "cone", false).unwrap();
        assert_eq!(m.vertices.len(), 4 * 4 * 5);
        assert_eq!(m.triangle_count(), 4 * (2 * 3 * 4 - 4));
        check_orientation(&m);
    }
}
