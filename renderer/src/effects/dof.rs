//! Depth of field (16.10) in f64: the circle of confusion, the signed and biased blur factor
//! the scene pass stores in alpha, and the blur pass's tap rule — the references of the `dof`
//! technique's checks.

/// (16.23): the circle of confusion's radius |focalDepth − d|/focalRange.
pub fn coc(focal_depth: f64, d: f64, focal_range: f64) -> f64 {
    (focal_depth - d).abs() / focal_range
}

/// (16.24) as the book's shader computes it: clamp(0.5 + (focalDistance + z)/focalRange, 0, 1)
/// with z the (negative) eye z, so 0.5 is in focus, above 0.5 in front of the focal plane and
/// below it behind; |a − 0.5| is (16.23)'s CoC clamped to 0.5. Background (no surface: the
/// caller passes `None`) is infinitely far: 0.
pub fn blur_factor(focal_distance: f64, z_eye: Option<f64>, focal_range: f64) -> f64 {
    match z_eye {
        Some(z) => (0.5 + (focal_distance + z) / focal_range).clamp(0.0, 1.0),
        None => 0.0,
    }
}

/// The blur pass's 8 Poisson-disc offsets (the first is the centre), in units of the disc
/// radius.
pub const POISSON: [[f64; 2]; 8] = [
    [0.0, 0.0],
    [0.527837, -0.85868],
    [-0.040088, 0.536087],
    [-0.670445, -0.179949],
    [-0.419418, -0.616039],
    [0.440453, -0.639399],
    [-0.757088, 0.349334],
    [0.574619, 0.685879],
];

/// The disc radius at blur 0.5, as a fraction of the image (texture coordinates).
pub const RADIUS_SCALE: f64 = 0.02;

/// The blur pass at one pixel: `centre_a` its blur factor, `taps` each tap's (high, low) RGBA
/// samples. Each tap mixes its sharp and blurred colour by its own blurriness
/// b = |high.a − 0.5| (at most 0.5, so as the book writes it even the blurriest tap keeps half
/// its sharp colour; the disc radius, `RADIUS_SCALE`·b, does the rest); a tap in front of the centre (tap.a ≥ centre's) gets full weight, so a
/// sharp background does not leak into a blurred foreground's edge. Returns Σ b·rgb / Σ b
/// (the centre's own high colour if every weight is 0).
pub fn gather(centre: [f64; 4], taps: &[([f64; 4], [f64; 4])]) -> [f64; 3] {
    let cd = centre[3];
    let (mut sum, mut weight) = ([0.0; 3], 0.0);
    for (high, low) in taps {
        let mut b = (high[3] - 0.5).abs();
        let mut tap = [0.0; 4];
        for k in 0..4 {
            tap[k] = high[k] + (low[k] - high[k]) * b;
        }
        if tap[3] >= cd {
            b = 1.0;
        }
        for k in 0..3 {
            sum[k] += tap[k] * b;
        }
        weight += b;
    }
    if weight > 0.0 {
        sum.map(|s| s / weight)
    } else {
        [centre[0], centre[1], centre[2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn in_focus_at_the_focal_plane_and_signed_either_side() {
        assert_eq!(blur_factor(6.0, Some(-6.0), 4.0), 0.5);
        assert_eq!(coc(6.0, 6.0, 4.0), 0.0);
        // Nearer than the focal plane: above 0.5; farther: below; |a - 0.5| is (16.23).
        let near = blur_factor(6.0, Some(-5.0), 4.0);
        let far = blur_factor(6.0, Some(-7.5), 4.0);
        assert!((near - 0.75).abs() < 1e-12 && (far - 0.125).abs() < 1e-12);
        assert!(((near - 0.5).abs() - coc(6.0, 5.0, 4.0)).abs() < 1e-12);
        assert_eq!(blur_factor(6.0, Some(-100.0), 4.0), 0.0);
        assert_eq!(blur_factor(6.0, None, 4.0), 0.0);
    }

    #[test]
    fn the_poisson_taps_fill_the_unit_disc() {
        assert_eq!(POISSON[0], [0.0, 0.0]);
        // The book's second tap lies 0.8% outside the disc; the others inside.
        let r: Vec<f64> = POISSON
            .iter()
            .map(|[x, y]| (x * x + y * y).sqrt())
            .collect();
        assert!(r.iter().all(|&r| r < 1.01), "{r:?}");
        assert!(r[2..].iter().all(|&r| (0.5..1.0).contains(&r)), "{r:?}");
    }

    #[test]
    fn a_sharp_pixel_keeps_its_colour_and_a_blurred_one_averages() {
        // All taps in focus (a = 0.5): b = 0, but every tap.a >= cd, so full weights.
        let c = [0.2, 0.4, 0.6, 0.5];
        let g = gather(c, &[(c, [1.0; 4]); 8]);
        assert!((0..3).all(|k| (g[k] - c[k]).abs() < 1e-12), "{g:?}");
        // The blurriest foreground pixel (a = 1, b = 0.5): as the book writes it, every tap is
        // half its sharp and half its low colour.
        let high = [1.0, 0.0, 0.0, 1.0];
        let low = [0.0, 0.0, 1.0, 1.0];
        assert_eq!(gather(high, &[(high, low); 8]), [0.5, 0.0, 0.5]);
        // A sharp background tap (a = 0.5) behind a blurred foreground centre (a = 0.9):
        // weight 0, no leak.
        let fg = [1.0, 1.0, 1.0, 0.9];
        let bg = [0.0, 0.0, 0.0, 0.5];
        let r = gather(fg, &[(fg, fg), (bg, bg)]);
        assert_eq!(r, [1.0, 1.0, 1.0]);
    }
}
