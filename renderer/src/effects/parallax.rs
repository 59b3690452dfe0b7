//! 16.7: parallax mapping (16.10), offset limiting (16.11), steep parallax, parallax occlusion
//! mapping (POM) and cone step mapping, all in tangent space over a height field H(p, q) in
//! [0, 1] (1 the top of the relief, the book's alpha = 1 − depth). `scale` is the relief's depth
//! in texture units; `v` the unit vector to the eye (v_z > 0). A ray descending into the relief
//! by depth d moves by −v.xy·scale·d/v_z in the texture; the book's listings add `dtex` with v
//! pointing from the eye, the same motion.
//!
//! The height field is sampled bilinearly between texel centres, wrapping (GL_REPEAT), by
//! [`HeightField::sample`]; the GLSL twin (ch16/parallax.glsl) does the same with texelFetch so
//! GPU and CPU agree to float rounding on any driver.
use glam::{DVec2, DVec3};

/// The cone ratio's cap: tan(π/4), the book's usual limit on the cone half-angle.
pub const MAX_CONE_RATIO: f64 = 1.0;

/// A `w`×`h` height field, row-major, heights in [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct HeightField {
    pub w: u32,
    pub h: u32,
    pub data: Vec<f32>,
}

impl HeightField {
    /// Texel (x, y), wrapping.
    pub fn fetch(&self, x: i64, y: i64) -> f64 {
        let (w, h) = (i64::from(self.w), i64::from(self.h));
        let i = (y.rem_euclid(h) * w + x.rem_euclid(w)) as usize;
        f64::from(self.data[i])
    }

    /// Bilinear between texel centres at texture coordinates `uv`, wrapping.
    pub fn sample(&self, uv: DVec2) -> f64 {
        let p = uv * DVec2::new(f64::from(self.w), f64::from(self.h)) - 0.5;
        let f = p.floor();
        let (x, y) = (f.x as i64, f.y as i64);
        let t = p - f;
        let a = self.fetch(x, y) * (1.0 - t.x) + self.fetch(x + 1, y) * t.x;
        let b = self.fetch(x, y + 1) * (1.0 - t.x) + self.fetch(x + 1, y + 1) * t.x;
        a * (1.0 - t.y) + b * t.y
    }

    /// The texel `uv` falls in (nearest), wrapping.
    pub fn nearest(&self, uv: DVec2) -> f64 {
        let p = (uv * DVec2::new(f64::from(self.w), f64::from(self.h))).floor();
        self.fetch(p.x as i64, p.y as i64)
    }

    /// The relief of the techniques: |sin·sin| domes on a grid with sharp grooves between them,
    /// `n`×`n` texels, `cells` periods across (2·cells domes per row).
    pub fn bumps(n: u32, cells: u32) -> HeightField {
        let mut data = Vec::with_capacity((n * n) as usize);
        let k = std::f64::consts::TAU * f64::from(cells);
        for y in 0..n {
            for x in 0..n {
                let u = (f64::from(x) + 0.5) / f64::from(n);
                let v = (f64::from(y) + 0.5) / f64::from(n);
                let bump = ((k * u).sin() * (k * v).sin()).abs();
                data.push((0.1 + 0.9 * bump) as f32);
            }
        }
        HeightField { w: n, h: n, data }
    }
}

/// A method's result: the texture coordinates it shades at and the relief height it reached.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub uv: DVec2,
    pub height: f64,
}

/// (16.10): h = scale·(1 − H) + bias, T1 = T0 − v.xy·h/v_z.
pub fn parallax(f: &HeightField, tex: DVec2, v: DVec3, scale: f64, bias: f64) -> Hit {
    let h = scale * (1.0 - f.sample(tex)) + bias;
    let uv = tex - v.truncate() * (h / v.z);
    Hit {
        uv,
        height: f.sample(uv),
    }
}

/// (16.11), offset limiting: T1 = T0 − v.xy·h, no division by v_z.
pub fn offset_limited(f: &HeightField, tex: DVec2, v: DVec3, scale: f64, bias: f64) -> Hit {
    let h = scale * (1.0 - f.sample(tex)) + bias;
    let uv = tex - v.truncate() * h;
    Hit {
        uv,
        height: f.sample(uv),
    }
}

/// Steep parallax: layers of 1/`steps` from height 1 down, stepping the texture coordinates
/// until the height field rises above the layer. Returns also the step's texture offset.
fn steep_march(f: &HeightField, tex: DVec2, v: DVec3, scale: f64, steps: u32) -> (Hit, DVec2, f64) {
    let step = 1.0 / f64::from(steps);
    let dtex = v.truncate() * (scale * step / v.z);
    let mut height = 1.0;
    let mut tx = tex;
    let mut h = f.sample(tx);
    // At most `steps` layers: height reaches 0, where every H ≥ 0 stops the loop.
    for _ in 0..steps {
        if h >= height {
            break;
        }
        height -= step;
        tx -= dtex;
        h = f.sample(tx);
    }
    (Hit { uv: tx, height }, dtex, h)
}

pub fn steep(f: &HeightField, tex: DVec2, v: DVec3, scale: f64, steps: u32) -> Hit {
    steep_march(f, tex, v, scale, steps).0
}

/// POM: after the steep loop, the segment between the last two layers is intersected with the
/// height field linearly: hPrev = H(tPrev) − (height + step), hCur = H − height,
/// w = hCur/(hCur − hPrev), tx = mix(tx, tPrev, w).
pub fn pom(f: &HeightField, tex: DVec2, v: DVec3, scale: f64, steps: u32) -> Hit {
    let (hit, dtex, h) = steep_march(f, tex, v, scale, steps);
    if hit.height >= 1.0 {
        return hit;
    }
    let step = 1.0 / f64::from(steps);
    let prev = hit.uv + dtex;
    let h_prev = f.sample(prev) - (hit.height + step);
    let h_cur = h - hit.height;
    let denom = h_cur - h_prev;
    let w = if denom.abs() > 0.0 {
        h_cur / denom
    } else {
        0.0
    };
    Hit {
        uv: hit.uv + (prev - hit.uv) * w,
        height: hit.height + w * step,
    }
}

/// Cone step mapping: from depth z = 0 at `tex`, each step goes to where the ray meets the cone
/// of the current texel (apex on the surface, ratio c = width/height, opening upwards):
/// Δz = c·(D − z)/(|Δuv/Δz| + c), D = 1 − H the surface's depth. The cones hold no height field,
/// so the ray approaches the surface from above and never passes it.
pub fn cone_step(
    f: &HeightField,
    cones: &HeightField,
    tex: DVec2,
    v: DVec3,
    scale: f64,
    steps: u32,
) -> Hit {
    let ds = -v.truncate() * (scale / v.z);
    let len = ds.length();
    let mut z = 0.0;
    for _ in 0..steps {
        let uv = tex + ds * z;
        let d = 1.0 - f.sample(uv) - z;
        if d <= 0.0 {
            break;
        }
        let c = cones.nearest(uv);
        z += c * d / (len + c);
    }
    Hit {
        uv: tex + ds * z,
        height: 1.0 - z,
    }
}

/// The cone ratio of every texel: min over the texels q higher than p of
/// (dist(p, q) − r)/(H(q) − H(p)) (texture units per unit height, wrapping distances), capped at
/// [`MAX_CONE_RATIO`]. r, half a texel's diagonal, makes the cone safe for an apex anywhere in
/// the texel (the stepping uses the cone of the texel the ray is over).
pub fn cone_map(f: &HeightField) -> HeightField {
    let (w, h) = (i64::from(f.w), i64::from(f.h));
    let r = 0.5 * (1.0 / (w * w) as f64 + 1.0 / (h * h) as f64).sqrt();
    let mut data = Vec::with_capacity(f.data.len());
    for y in 0..h {
        for x in 0..w {
            let hp = f.fetch(x, y);
            let mut c2 = MAX_CONE_RATIO * MAX_CONE_RATIO;
            for qy in 0..h {
                for qx in 0..w {
                    let dh = f.fetch(qx, qy) - hp;
                    if dh <= 0.0 {
                        continue;
                    }
                    let dx = wrap_dist(qx - x, w) / w as f64;
                    let dy = wrap_dist(qy - y, h) / h as f64;
                    let d = ((dx * dx + dy * dy).sqrt() - r).max(0.0);
                    c2 = c2.min(d * d / (dh * dh));
                }
            }
            data.push(c2.sqrt() as f32);
        }
    }
    HeightField {
        w: f.w,
        h: f.h,
        data,
    }
}

/// |d| as the shorter way round a period of `n`.
fn wrap_dist(d: i64, n: i64) -> f64 {
    let d = d.rem_euclid(n);
    d.min(n - d) as f64
}

/// The reference: the ray marched in `samples` equal depth steps to the first sample below the
/// surface, then bisected 48 times: the first intersection's height and texture coordinates.
pub fn ray_march(f: &HeightField, tex: DVec2, v: DVec3, scale: f64, samples: u32) -> Hit {
    let ds = -v.truncate() * (scale / v.z);
    let below = |z: f64| 1.0 - z <= f.sample(tex + ds * z);
    let mut hi = 0.0;
    let mut lo = 1.0;
    if below(0.0) {
        return Hit {
            uv: tex,
            height: 1.0,
        };
    }
    for i in 1..=samples {
        let z = f64::from(i) / f64::from(samples);
        if below(z) {
            lo = z;
            hi = f64::from(i - 1) / f64::from(samples);
            break;
        }
    }
    for _ in 0..48 {
        let m = 0.5 * (hi + lo);
        if below(m) {
            lo = m;
        } else {
            hi = m;
        }
    }
    Hit {
        uv: tex + ds * lo,
        height: 1.0 - lo,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn views() -> Vec<(DVec2, DVec3)> {
        let mut out = Vec::new();
        for i in 0..40 {
            let a = f64::from(i) * 0.7;
            let tilt = 0.35 + 0.5 * (f64::from(i) * 0.37).sin().abs();
            let v = DVec3::new(tilt * a.cos(), tilt * a.sin(), 1.0).normalize();
            let tex = DVec2::new(0.13 + 0.021 * f64::from(i), 0.71 - 0.017 * f64::from(i));
            out.push((tex, v));
        }
        out
    }

    #[test]
    fn bilinear_sampling_hits_texel_centres_and_wraps() {
        let f = HeightField {
            w: 2,
            h: 2,
            data: vec![0.0, 1.0, 0.5, 0.25],
        };
        assert!((f.sample(DVec2::new(0.25, 0.25)) - 0.0).abs() < 1e-12);
        assert!((f.sample(DVec2::new(0.75, 0.25)) - 1.0).abs() < 1e-12);
        assert!((f.sample(DVec2::new(1.25, -0.75)) - 0.0).abs() < 1e-12);
        // Halfway between texel 0 and its wrapped neighbour 1.
        assert!((f.sample(DVec2::new(0.0, 0.25)) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn flat_relief_gives_no_parallax_and_every_method_agrees() {
        let f = HeightField {
            w: 4,
            h: 4,
            data: vec![1.0; 16],
        };
        let cones = cone_map(&f);
        let (tex, v) = (DVec2::new(0.3, 0.6), DVec3::new(0.5, 0.2, 0.8).normalize());
        for hit in [
            parallax(&f, tex, v, 0.1, 0.0),
            offset_limited(&f, tex, v, 0.1, 0.0),
            steep(&f, tex, v, 0.1, 10),
            pom(&f, tex, v, 0.1, 10),
            cone_step(&f, &cones, tex, v, 0.1, 16),
            ray_march(&f, tex, v, 0.1, 64),
        ] {
            assert!((hit.uv - tex).length() < 1e-12 && (hit.height - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn parallax_shift_is_the_depth_along_the_view_over_vz() {
        let f = HeightField {
            w: 1,
            h: 1,
            data: vec![0.5],
        };
        let v = DVec3::new(0.6, 0.0, 0.8);
        let hit = parallax(&f, DVec2::ZERO, v, 0.1, 0.0);
        assert!((hit.uv.x + 0.6 * 0.05 / 0.8).abs() < 1e-12);
        let lim = offset_limited(&f, DVec2::ZERO, v, 0.1, 0.0);
        assert!((lim.uv.x + 0.6 * 0.05).abs() < 1e-12);
        // On a constant relief the exact intersection is that shift.
        let r = ray_march(&f, DVec2::ZERO, v, 0.1, 256);
        assert!((r.uv - hit.uv).length() < 1e-9 && (r.height - 0.5).abs() < 1e-9);
    }

    #[test]
    fn pom_and_cone_step_converge_to_the_ray_march() {
        let f = HeightField::bumps(32, 2);
        let cones = cone_map(&f);
        let (mut pom_err, mut cone_err, mut steep_err) = (0.0f64, 0.0f64, 0.0f64);
        let mut overshoot = 0.0f64;
        for (tex, v) in views() {
            let r = ray_march(&f, tex, v, 0.08, 4096);
            steep_err = steep_err.max((steep(&f, tex, v, 0.08, 32).height - r.height).abs());
            pom_err = pom_err.max((pom(&f, tex, v, 0.08, 32).height - r.height).abs());
            let c = cone_step(&f, &cones, tex, v, 0.08, 64);
            cone_err = cone_err.max((c.height - r.height).abs());
            overshoot = overshoot.max(r.height - c.height);
        }
        // Steep parallax is within one layer; POM's linear intersection refines it.
        assert!(steep_err <= 1.0 / 32.0 + 1e-9, "steep {steep_err}");
        assert!(pom_err < 1e-3, "pom {pom_err}");
        assert!(cone_err < 1e-4, "cone {cone_err}");
        // The shrunk cones are conservative: the ray never passes the surface.
        assert!(
            overshoot < 1e-9,
            "cone step passed the surface by {overshoot}"
        );
    }

    #[test]
    fn cone_map_cones_hold_no_relief_and_are_tight() {
        let f = HeightField::bumps(16, 2);
        let c = cone_map(&f);
        for y in 0..16i64 {
            for x in 0..16i64 {
                let cp = c.fetch(x, y);
                assert!(cp > 0.0 && cp <= MAX_CONE_RATIO + 1e-7);
                let mut tight = cp >= MAX_CONE_RATIO - 1e-7;
                let r = 0.5 * (2.0f64 / 256.0).sqrt();
                for qy in 0..16i64 {
                    for qx in 0..16i64 {
                        let dh = f.fetch(qx, qy) - f.fetch(x, y);
                        let d = ((wrap_dist(qx - x, 16) / 16.0).powi(2)
                            + (wrap_dist(qy - y, 16) / 16.0).powi(2))
                        .sqrt()
                            - r;
                        if dh > 0.0 {
                            // Inside the cone means d < c·dh.
                            assert!(
                                d.max(0.0) >= cp * dh * (1.0 - 1e-6),
                                "texel ({x},{y}) pierced"
                            );
                            tight |= (d.max(0.0) - cp * dh).abs() < 1e-6;
                        }
                    }
                }
                assert!(tight, "texel ({x},{y}): cone wider than needed");
            }
        }
    }
}
