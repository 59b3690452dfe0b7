//! Non-photorealistic shading (ch. 19) on the CPU: the book's toon quantisation (19.1), Gooch
//! shading (19.1)–(19.2) and the watercolour layers (19.3)–(19.5), with the book's constants.
//! The GLSL twins are in shaders-glsl/common/npr.glsl; the techniques (techniques::ch19) use
//! them and a test checks the two.
use glam::Vec3;

/// 19.1's colours and exponent.
pub const TOON_DIFFUSE: Vec3 = Vec3::new(1.0, 0.9, 0.0);
pub const TOON_SPECULAR: Vec3 = Vec3::ONE;
pub const TOON_SPEC_POWER: f32 = 50.0;

/// The book's diffuse quantisation of max(n·l, 0): < 0.2 → 0.2, < 0.5 → 0.5, < 0.8 → 0.8,
/// else 1 (the tests are strict).
pub fn toon_diffuse(d: f32) -> f32 {
    let d = d.max(0.0);
    if d < 0.2 {
        0.2
    } else if d < 0.5 {
        0.5
    } else if d < 0.8 {
        0.8
    } else {
        1.0
    }
}

/// The book's specular quantisation of max(n·h, 0)^50: < 0.5 → 0, else 1.
pub fn toon_specular(s: f32) -> f32 {
    if s < 0.5 {
        0.0
    } else {
        1.0
    }
}

/// 19.1's colour: quantised diffuse·yellow + quantised specular·white.
pub fn toon(n_dot_l: f32, n_dot_h: f32) -> Vec3 {
    toon_diffuse(n_dot_l) * TOON_DIFFUSE
        + toon_specular(n_dot_h.max(0.0).powf(TOON_SPEC_POWER)) * TOON_SPECULAR
}

/// 19.3's constants: c, α, β and the specular exponent.
pub const GOOCH_COLOUR: Vec3 = Vec3::splat(0.6);
pub const GOOCH_ALPHA: f32 = 0.45;
pub const GOOCH_BETA: f32 = 0.45;
pub const GOOCH_SPEC_POWER: f32 = 70.0;

/// (19.2): c_cool = c + α·(0, 0, 1), c_warm = c + β·(1, 1, 0).
pub fn gooch_cool_warm(c: Vec3, alpha: f32, beta: f32) -> (Vec3, Vec3) {
    (c + alpha * Vec3::Z, c + beta * Vec3::new(1.0, 1.0, 0.0))
}

/// (19.1) as the book prints it: ((1 + n·l)/2)·c_cool + ((1 − n·l)/2)·c_warm + max(n·h, 0)^p.
/// The book gives the cool colour the weight that grows toward the light; Gooch et al. (1998)
/// give it to the warm one. This follows the book; [`gooch_1998`] is the original.
pub fn gooch(n_dot_l: f32, n_dot_h: f32, c: Vec3, alpha: f32, beta: f32, p: f32) -> Vec3 {
    let (cool, warm) = gooch_cool_warm(c, alpha, beta);
    0.5 * (1.0 + n_dot_l) * cool
        + 0.5 * (1.0 - n_dot_l) * warm
        + Vec3::splat(n_dot_h.max(0.0).powf(p))
}

/// Gooch et al. (1998): warm toward the light.
pub fn gooch_1998(n_dot_l: f32, n_dot_h: f32, c: Vec3, alpha: f32, beta: f32, p: f32) -> Vec3 {
    gooch(-n_dot_l, n_dot_h, c, alpha, beta, p)
}

/// 19.4's vertex-shader constants.
pub const WATER_AMBIENT: Vec3 = Vec3::splat(0.4);
pub const WATER_DIFFUSE: Vec3 = Vec3::new(0.0, 0.0, 1.0);
pub const WATER_SPEC_POWER: f32 = 50.0;

/// The two layer thicknesses of the book's vertex shader: diffuse
/// (1 − max(n·h, 0)^50)·(1 − diffuse) (19.3) and unlit (1 − max(n·l, 0))·(1 − ambient) (19.4);
/// `soft` is the softer-contour variant, which scales the diffuse layer by max(n·v, 0).
pub fn watercolor_layers(n_dot_l: f32, n_dot_h: f32, n_dot_v: f32, soft: bool) -> (Vec3, Vec3) {
    let spec = n_dot_h.max(0.0).powf(WATER_SPEC_POWER);
    let mut diff = (1.0 - spec) * (Vec3::ONE - WATER_DIFFUSE);
    if soft {
        diff *= n_dot_v.max(0.0);
    }
    let unlit = (1.0 - n_dot_l.max(0.0)) * (Vec3::ONE - WATER_AMBIENT);
    (diff, unlit)
}

/// (19.5) with the brush-stroke noise: 1 − diffuse·unlit·noise.
pub fn watercolor(n_dot_l: f32, n_dot_h: f32, n_dot_v: f32, noise: f32, soft: bool) -> Vec3 {
    let (d, u) = watercolor_layers(n_dot_l, n_dot_h, n_dot_v, soft);
    Vec3::ONE - d * u * noise
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toon_quantisation_has_the_books_steps() {
        for (d, q) in [
            (0.1, 0.2),
            (0.2, 0.5),
            (0.3, 0.5),
            (0.6, 0.8),
            (0.85, 1.0),
            (-0.5, 0.2),
        ] {
            assert_eq!(toon_diffuse(d), q, "{d}");
        }
        assert_eq!(toon_specular(0.49), 0.0);
        assert_eq!(toon_specular(0.5), 1.0);
        assert_eq!(toon(1.0, 1.0), TOON_DIFFUSE + Vec3::ONE);
        assert_eq!(toon(0.3, 0.9), 0.5 * TOON_DIFFUSE, "0.9^50 < 0.5");
    }

    #[test]
    fn gooch_has_the_books_colours() {
        let g = |nl| {
            gooch(
                nl,
                0.0,
                GOOCH_COLOUR,
                GOOCH_ALPHA,
                GOOCH_BETA,
                GOOCH_SPEC_POWER,
            )
        };
        assert!((g(1.0) - Vec3::new(0.6, 0.6, 1.05)).length() < 1e-6);
        assert!((g(-1.0) - Vec3::new(1.05, 1.05, 0.6)).length() < 1e-6);
        assert!((g(0.0) - Vec3::splat(0.825)).length() < 1e-6);
        let o = gooch_1998(
            1.0,
            0.0,
            GOOCH_COLOUR,
            GOOCH_ALPHA,
            GOOCH_BETA,
            GOOCH_SPEC_POWER,
        );
        assert!(
            (o - Vec3::new(1.05, 1.05, 0.6)).length() < 1e-6,
            "warm toward the light"
        );
    }

    #[test]
    fn watercolor_is_white_where_lit_and_always_blue() {
        for soft in [false, true] {
            assert_eq!(watercolor(1.0, 0.3, 0.5, 0.8, soft), Vec3::ONE);
            for (nl, nh, nv, ns) in [
                (0.0, 0.0, 1.0, 1.0),
                (-1.0, 0.2, 0.7, 0.5),
                (0.5, 0.99, 0.1, 0.9),
            ] {
                let c = watercolor(nl, nh, nv, ns, soft);
                assert_eq!(c.z, 1.0);
                assert!(c.x <= 1.0 && c.x >= 0.0 && c.x == c.y);
            }
        }
        // Unlit, no highlight, full noise: 1 − 1·0.6 = 0.4 in red and green.
        assert!((watercolor(0.0, 0.0, 1.0, 1.0, false) - Vec3::new(0.4, 0.4, 1.0)).length() < 1e-6);
    }
}
