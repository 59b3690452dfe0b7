//! 16.5: reflection and refraction of an environment. GLSL's `reflect` and `refract`, Snell's
//! law as the independent reference, the book's chromatic indices and its Fresnel
//! approximation (and Schlick's, the one most renderers use).
use glam::DVec3;

/// The book's per-channel ratio of indices η = n1/n2 for chromatic dispersion (R, G, B).
pub const CHROMATIC_ETA: [f64; 3] = [0.9, 0.92, 0.94];
/// The book's Fresnel power: f = max(0, v·n)^5.
pub const FRESNEL_POWER: i32 = 5;

/// GLSL `reflect(i, n)` = i − 2(n·i)n, incident `i` towards the surface, unit `n`.
pub fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// GLSL `refract(i, n, eta)`: unit incident `i`, unit `n` facing against `i`, eta = n1/n2;
/// zero on total internal reflection.
pub fn refract(i: DVec3, n: DVec3, eta: f64) -> DVec3 {
    let c = n.dot(i);
    let k = 1.0 - eta * eta * (1.0 - c * c);
    if k < 0.0 {
        DVec3::ZERO
    } else {
        eta * i - (eta * c + k.sqrt()) * n
    }
}

/// Snell's law built from angles, independent of [`refract`]'s algebra: sin θt = η sin θi, the
/// transmitted ray in the plane of `i` and `n`, on the far side. `None` on total internal
/// reflection.
pub fn snell(i: DVec3, n: DVec3, eta: f64) -> Option<DVec3> {
    let i = super::unit(i);
    let cos_i = -n.dot(i);
    let sin_i = (1.0 - cos_i * cos_i).max(0.0).sqrt();
    let sin_t = eta * sin_i;
    if sin_t > 1.0 {
        return None;
    }
    let theta_t = sin_t.asin();
    // Tangential unit direction of the incident ray in the surface plane.
    let tangential = i + cos_i * n;
    let along = tangential.try_normalize().unwrap_or(DVec3::ZERO);
    Some(theta_t.sin() * along - theta_t.cos() * n)
}

/// The book's Fresnel term f = max(0, v·n)^5 (`v` to the eye): weights the refraction, its
/// complement the reflection (1 at normal incidence, 0 at grazing).
pub fn fresnel_book(v: DVec3, n: DVec3) -> f64 {
    v.dot(n).max(0.0).powi(FRESNEL_POWER)
}

/// Schlick's Fresnel reflectance F = F0 + (1 − F0)(1 − v·n)^5 with F0 = ((1 − η)/(1 + η))²:
/// weights the reflection.
pub fn fresnel_schlick(v: DVec3, n: DVec3, eta: f64) -> f64 {
    let f0 = ((1.0 - eta) / (1.0 + eta)).powi(2);
    f0 + (1.0 - f0) * (1.0 - v.dot(n).clamp(0.0, 1.0)).powi(5)
}

/// The book's chromatic refraction with Fresnel: reflect(−v) and per-channel refract(−v, n,
/// η_c) looked up in `env`, mixed as reflection·(1 − f) + refraction·f.
pub fn chromatic(env: &dyn Fn(DVec3) -> DVec3, v: DVec3, n: DVec3) -> DVec3 {
    let (v, n) = (super::unit(v), super::unit(n));
    let reflected = env(reflect(-v, n));
    let t = CHROMATIC_ETA.map(|eta| env(refract(-v, n, eta)));
    let refracted = DVec3::new(t[0].x, t[1].y, t[2].z);
    let f = fresnel_book(v, n);
    reflected * (1.0 - f) + refracted * f
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    #[test]
    fn refract_obeys_snell_and_reflect_mirrors() {
        let mut s = 3;
        let mut tir = 0;
        for k in 0..500 {
            let n = DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)).normalize();
            let mut i = DVec3::new(lcg(&mut s), lcg(&mut s), lcg(&mut s)).normalize();
            if i.dot(n) > 0.0 {
                i = -i;
            }
            let eta = [0.9, 0.92, 0.94, 1.0 / 1.33, 1.33, 1.5][k % 6];
            let t = refract(i, n, eta);
            match snell(i, n, eta) {
                Some(want) => assert!((t - want).length() < 1e-9, "{t} vs {want}"),
                None => {
                    assert_eq!(t, DVec3::ZERO);
                    tir += 1;
                }
            }
            let r = reflect(i, n);
            assert!((r.dot(n) + i.dot(n)).abs() < 1e-12 && (r.length() - 1.0).abs() < 1e-12);
        }
        assert!(
            tir > 0,
            "η > 1 must reach total internal reflection somewhere"
        );
    }

    #[test]
    fn fresnel_terms_at_normal_and_grazing_incidence() {
        assert_eq!(fresnel_book(DVec3::Z, DVec3::Z), 1.0);
        assert_eq!(fresnel_book(DVec3::X, DVec3::Z), 0.0);
        assert!((fresnel_schlick(DVec3::Z, DVec3::Z, 1.0 / 1.5) - 0.04).abs() < 1e-12);
        assert!((fresnel_schlick(DVec3::X, DVec3::Z, 1.0 / 1.5) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn chromatic_refraction_splits_channels_by_their_index() {
        // An environment that is each channel's direction component: the refracted red
        // bends most (η 0.9), so at 45° its x component is the smallest.
        let env = |d: DVec3| d;
        let v = DVec3::new(-1.0, 0.0, 1.0).normalize();
        let c = chromatic(&env, v, DVec3::Z);
        let f = fresnel_book(v, DVec3::Z);
        let t = CHROMATIC_ETA.map(|e| refract(-v, DVec3::Z, e));
        let r = reflect(-v, DVec3::Z);
        let want = r * (1.0 - f) + DVec3::new(t[0].x, t[1].y, t[2].z) * f;
        assert!((c - want).length() < 1e-12);
        assert!(t[0].x < t[1].x && t[1].x < t[2].x);
    }
}
