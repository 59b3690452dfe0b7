//! L-systems (18.3): an axiom and rules rewritten in parallel, every grammar the book gives,
//! and the 2D and 3D turtles of Tables 18.1–18.2 with the branch stack.
//!
//! Symbols: `F` move forward drawing, `f` move forward without drawing, `+`/`-` turn left/right
//! (2D) or yaw left/right about the up axis (3D), `&`/`^` pitch down/up about the left axis,
//! `\`/`/` roll left/right about the heading, `|` turn around, `[`/`]` push/pop the state;
//! every other symbol (X, Y, A, B, C) only drives the rewriting. The book writes − for minus;
//! the grammars here use ASCII `-`.
//!
//! Where the book gives no angle (the dragon, the trees) the standard angles of Prusinkiewicz
//! & Lindenmayer, *The Algorithmic Beauty of Plants* (1990) are used and documented in
//! [`SYSTEMS`]: 90° for the dragon, 25.7° and 22.5° for the bracketed trees, 22.5° for the 3D
//! ones.
use glam::{Mat3, Vec2, Vec3};

/// Bounds: the rewritten string's length and the iteration count.
pub const MAX_SYMBOLS: usize = 4_000_000;
pub const MAX_ITERATIONS: u32 = 12;

/// One grammar: axiom, rules (symbol → replacement), turning angle in degrees.
#[derive(Clone, Copy, Debug)]
pub struct LSystem {
    pub name: &'static str,
    pub axiom: &'static str,
    pub rules: &'static [(char, &'static str)],
    pub angle: f32,
    /// Drawn in 3D (Table 18.2's turtle) rather than 2D.
    pub three_d: bool,
    /// The iteration count the book's figure shows (or a readable default).
    pub iterations: u32,
}

/// Every grammar of §18.3.
pub const SYSTEMS: &[LSystem] = &[
    LSystem {
        name: "fibonacci",
        axiom: "a",
        rules: &[('a', "ab"), ('b', "a")],
        angle: 0.0,
        three_d: false,
        iterations: 5,
    },
    LSystem {
        name: "square",
        axiom: "F+F+F+F+",
        rules: &[],
        angle: 90.0,
        three_d: false,
        iterations: 0,
    },
    // The self-similar curves of Figs. 18.1-18.2 as L-systems (the book draws them without
    // grammars; these are the standard ones): Peano (two iterations), Hilbert (three).
    LSystem {
        name: "peano",
        axiom: "X",
        rules: &[
            ('X', "XFYFX+F+YFXFY-F-XFYFX"),
            ('Y', "YFXFY-F-XFYFX+F+YFXFY"),
        ],
        angle: 90.0,
        three_d: false,
        iterations: 2,
    },
    LSystem {
        name: "hilbert",
        axiom: "A",
        rules: &[('A', "+BF-AFA-FB+"), ('B', "-AF+BFB+FA-")],
        angle: 90.0,
        three_d: false,
        iterations: 3,
    },
    // Fig. 18.9.
    LSystem {
        name: "koch-island",
        axiom: "F+F+F+F+",
        rules: &[('F', "F+F-F-FF+F+F-F")],
        angle: 90.0,
        three_d: false,
        iterations: 3,
    },
    // Fig. 18.10; the book states no angle: 90°.
    LSystem {
        name: "dragon",
        axiom: "FX",
        rules: &[('X', "X+YF"), ('Y', "FX-Y")],
        angle: 90.0,
        three_d: false,
        iterations: 12,
    },
    // Fig. 18.11 (first four iterations); no angle given: 25.7° (ABOP Fig. 1.24a).
    LSystem {
        name: "tree",
        axiom: "F",
        rules: &[('F', "F[-F]F[+F][F]")],
        angle: 25.7,
        three_d: false,
        iterations: 4,
    },
    // Fig. 18.12 (the book lists the rule twice); 22.5° (ABOP Fig. 1.24f).
    LSystem {
        name: "plant",
        axiom: "X",
        rules: &[('X', "F-[[X]+X]+F[+FX]-X"), ('F', "FF")],
        angle: 22.5,
        three_d: false,
        iterations: 5,
    },
    // The further rule sets: 20° and 25.7° (ABOP Fig. 1.24d, e) and 22.5°.
    LSystem {
        name: "tree-b",
        axiom: "X",
        rules: &[('X', "F[+X][-X]FX"), ('F', "FF")],
        angle: 25.7,
        three_d: false,
        iterations: 6,
    },
    LSystem {
        name: "tree-c",
        axiom: "X",
        rules: &[('X', "F[+X]F[-X]+X"), ('F', "FF")],
        angle: 20.0,
        three_d: false,
        iterations: 6,
    },
    LSystem {
        name: "tree-d",
        axiom: "X",
        rules: &[('X', "F[++X]-F[--X]X")],
        angle: 22.5,
        three_d: false,
        iterations: 7,
    },
    // The 3D examples (Table 18.2's turtle).
    LSystem {
        name: "tree-3d",
        axiom: "F",
        rules: &[('F', "F[-F]\\[F]/[+F][F]")],
        angle: 22.5,
        three_d: true,
        iterations: 4,
    },
    LSystem {
        name: "bush-3d",
        axiom: "AB",
        rules: &[('A', "[F[+FCA][-FCA]]"), ('B', "[F[\\FCB]][/FCB]")],
        angle: 22.5,
        three_d: true,
        iterations: 6,
    },
];

/// Looks a grammar up by name.
pub fn find(name: &str) -> Option<&'static LSystem> {
    SYSTEMS.iter().find(|s| s.name == name)
}

/// Why a string could not be produced or drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum LError {
    /// The string would pass [`MAX_SYMBOLS`].
    TooLong { iterations: u32, length: usize },
    /// A `]` with an empty stack.
    UnbalancedPop { at: usize },
}

impl std::fmt::Display for LError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LError::TooLong { iterations, length } => write!(
                f,
                "the L-system string passes {MAX_SYMBOLS} symbols ({length}) at iteration {iterations}"
            ),
            LError::UnbalancedPop { at } => write!(f, "']' at symbol {at} with an empty stack"),
        }
    }
}

impl LSystem {
    /// The string after `n` parallel rewrites.
    pub fn expand(&self, n: u32) -> Result<String, LError> {
        let mut s = self.axiom.to_string();
        for it in 0..n.min(MAX_ITERATIONS) {
            let length: usize = s.chars().map(|c| self.rule(c).map_or(1, |r| r.len())).sum();
            if length > MAX_SYMBOLS {
                return Err(LError::TooLong {
                    iterations: it + 1,
                    length,
                });
            }
            let mut next = String::with_capacity(length);
            for c in s.chars() {
                match self.rule(c) {
                    Some(r) => next.push_str(r),
                    None => next.push(c),
                }
            }
            s = next;
        }
        Ok(s)
    }

    fn rule(&self, c: char) -> Option<&'static str> {
        self.rules.iter().find(|r| r.0 == c).map(|r| r.1)
    }
}

/// A stochastic L-system (18.3's "several rules per symbol, each with a probability"): each
/// occurrence of a symbol picks one of its replacements with its probability, from a seeded
/// sequence, so a seed fixes the plant.
#[derive(Clone, Copy, Debug)]
pub struct Stochastic {
    pub name: &'static str,
    pub axiom: &'static str,
    /// Symbol → (replacement, probability); a symbol's probabilities sum to 1.
    pub rules: &'static [(char, &'static [(&'static str, f32)])],
    pub angle: f32,
    pub iterations: u32,
}

/// Prusinkiewicz & Lindenmayer's stochastic plant (ABOP Fig. 1.27; the book gives no
/// grammar): F → F[+F]F[−F]F | F[+F]F | F[−F]F with probabilities 0.33, 0.33, 0.34, 25.7°.
pub const STOCHASTIC_PLANT: Stochastic = Stochastic {
    name: "stochastic-plant",
    axiom: "F",
    rules: &[(
        'F',
        &[("F[+F]F[-F]F", 0.33), ("F[+F]F", 0.33), ("F[-F]F", 0.34)],
    )],
    angle: 25.7,
    iterations: 5,
};

impl Stochastic {
    /// The string after `n` parallel rewrites, choices drawn from `seed`.
    pub fn expand(&self, n: u32, seed: u64) -> Result<String, LError> {
        let mut rng = crate::util::SplitMix64::new(seed);
        let mut s = self.axiom.to_string();
        for it in 0..n.min(MAX_ITERATIONS) {
            let mut next = String::new();
            for c in s.chars() {
                match self.rules.iter().find(|r| r.0 == c) {
                    Some((_, choices)) => {
                        let u = rng.unit();
                        let mut acc = 0.0;
                        let mut pick = choices.last().map_or("", |c| c.0);
                        for (rep, p) in choices.iter() {
                            acc += p;
                            if u < acc {
                                pick = rep;
                                break;
                            }
                        }
                        next.push_str(pick);
                    }
                    None => next.push(c),
                }
                if next.len() > MAX_SYMBOLS {
                    return Err(LError::TooLong {
                        iterations: it + 1,
                        length: next.len(),
                    });
                }
            }
            s = next;
        }
        Ok(s)
    }
}

/// The 2D turtle's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turtle2 {
    pub pos: Vec2,
    /// Heading in radians from +x, counter-clockwise.
    pub heading: f32,
}

/// The 2D turtle's drawing: segments, the final state and the deepest stack.
#[derive(Clone, Debug)]
pub struct Drawing2 {
    pub segments: Vec<[Vec2; 2]>,
    pub end: Turtle2,
    pub max_depth: usize,
    pub stack_left: usize,
}

/// Runs Table 18.1's turtle over `s` from the origin heading +y (up), unit steps,
/// `angle_deg` turns.
pub fn turtle2(s: &str, angle_deg: f32) -> Result<Drawing2, LError> {
    turtle2_jittered(s, angle_deg, 0.0, 0)
}

/// [`turtle2`] with 18.3's random variation: every F and f step is 1 + `jitter`·rand long,
/// rand uniform in [−1, 1) from `seed`.
pub fn turtle2_jittered(
    s: &str,
    angle_deg: f32,
    jitter: f32,
    seed: u64,
) -> Result<Drawing2, LError> {
    let mut rng = crate::util::SplitMix64::new(seed);
    let a = angle_deg.to_radians();
    let mut t = Turtle2 {
        pos: Vec2::ZERO,
        heading: std::f32::consts::FRAC_PI_2,
    };
    let mut stack = Vec::new();
    let mut segments = Vec::new();
    let mut max_depth = 0;
    for (i, c) in s.chars().enumerate() {
        match c {
            'F' | 'f' => {
                let step = if jitter == 0.0 {
                    1.0
                } else {
                    1.0 + jitter * rng.range(-1.0, 1.0)
                };
                let next = t.pos + step * Vec2::new(t.heading.cos(), t.heading.sin());
                if c == 'F' {
                    segments.push([t.pos, next]);
                }
                t.pos = next;
            }
            '+' => t.heading += a,
            '-' => t.heading -= a,
            '|' => t.heading += std::f32::consts::PI,
            '[' => {
                stack.push(t);
                max_depth = max_depth.max(stack.len());
            }
            ']' => t = stack.pop().ok_or(LError::UnbalancedPop { at: i })?,
            _ => {}
        }
    }
    Ok(Drawing2 {
        segments,
        end: t,
        max_depth,
        stack_left: stack.len(),
    })
}

/// The 3D turtle's state: position and the frame (heading H, left L, up U) as columns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turtle3 {
    pub pos: Vec3,
    pub frame: Mat3,
    /// Branch depth at this state (for tapering tubes).
    pub depth: u32,
}

/// A 3D segment with the branch depth it was drawn at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment3 {
    pub a: Vec3,
    pub b: Vec3,
    pub depth: u32,
}

/// Runs Table 18.2's turtle from the origin heading +y with left −x and up +z.
pub fn turtle3(s: &str, angle_deg: f32) -> Result<(Vec<Segment3>, Turtle3), LError> {
    let a = angle_deg.to_radians();
    let mut t = Turtle3 {
        pos: Vec3::ZERO,
        frame: Mat3::from_cols(Vec3::Y, Vec3::NEG_X, Vec3::Z),
        depth: 0,
    };
    let mut stack = Vec::new();
    let mut out = Vec::new();
    // Rotations in the turtle's own frame: R_U (yaw), R_L (pitch), R_H (roll).
    let rot = |t: &mut Turtle3, axis: usize, ang: f32| {
        let m = match axis {
            2 => Mat3::from_rotation_z(ang),
            1 => Mat3::from_rotation_y(ang),
            _ => Mat3::from_rotation_x(ang),
        };
        t.frame *= m;
    };
    for (i, c) in s.chars().enumerate() {
        match c {
            'F' | 'f' => {
                let next = t.pos + t.frame.x_axis;
                if c == 'F' {
                    out.push(Segment3 {
                        a: t.pos,
                        b: next,
                        depth: t.depth,
                    });
                }
                t.pos = next;
            }
            // Yaw about U: + turns H toward L.
            '+' => rot(&mut t, 2, a),
            '-' => rot(&mut t, 2, -a),
            // Pitch about L: & turns H down (toward −U).
            '&' => rot(&mut t, 1, a),
            '^' => rot(&mut t, 1, -a),
            // Roll about H: \ rolls left.
            '\\' => rot(&mut t, 0, a),
            '/' => rot(&mut t, 0, -a),
            '|' => rot(&mut t, 2, std::f32::consts::PI),
            '[' => {
                stack.push(t);
                t.depth += 1;
            }
            ']' => t = stack.pop().ok_or(LError::UnbalancedPop { at: i })?,
            _ => {}
        }
    }
    Ok((out, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(s: &str, c: char) -> usize {
        s.chars().filter(|&x| x == c).count()
    }

    #[test]
    fn fibonacci_lengths() {
        let f = find("fibonacci").unwrap();
        let words: Vec<String> = (0..5).map(|n| f.expand(n).unwrap()).collect();
        assert_eq!(words, ["a", "ab", "aba", "abaab", "abaababa"]);
        // |w_n| = Fib(n + 2).
        let (mut a, mut b) = (1usize, 1usize);
        for n in 0..=MAX_ITERATIONS {
            (a, b) = (b, a + b);
            assert_eq!(f.expand(n).unwrap().len(), a, "n = {n}");
        }
    }

    #[test]
    fn the_square_and_the_koch_island_close() {
        let d = turtle2("F+F+F+F+", 90.0).unwrap();
        assert_eq!(d.segments.len(), 4);
        assert!(d.end.pos.length() < 1e-5);
        let k = find("koch-island").unwrap();
        for n in 0..4 {
            let s = k.expand(n).unwrap();
            assert_eq!(count(&s, 'F'), 4 * 8usize.pow(n));
            // Each F adds 6 turns: 4 + 6·4·(8ⁿ − 1)/7 of them.
            let turns = 4 + 24 * (8usize.pow(n) - 1) / 7;
            assert_eq!(s.len(), 4 * 8usize.pow(n) + turns);
            let d = turtle2(&s, 90.0).unwrap();
            assert_eq!(d.segments.len(), 4 * 8usize.pow(n));
            assert!(
                d.end.pos.length() < 1e-2,
                "closed at n = {n}: {}",
                d.end.pos
            );
            let turns = (d.end.heading - std::f32::consts::FRAC_PI_2) / std::f32::consts::TAU;
            assert!((turns - turns.round()).abs() < 1e-3, "heading restored");
        }
    }

    #[test]
    fn dragon_and_tree_counts_and_balanced_stacks() {
        let dragon = find("dragon").unwrap();
        for n in 0..12 {
            assert_eq!(count(&dragon.expand(n).unwrap(), 'F'), 1 << n);
        }
        let tree = find("tree").unwrap();
        for n in 0..6 {
            let s = tree.expand(n).unwrap();
            assert_eq!(count(&s, 'F'), 5usize.pow(n));
            assert_eq!(count(&s, '['), count(&s, ']'));
            let d = turtle2(&s, tree.angle).unwrap();
            assert_eq!(d.stack_left, 0);
            assert_eq!(d.segments.len(), 5usize.pow(n));
        }
        // Closed forms for the X/F systems: X count and F count recurrences.
        let plant = find("plant").unwrap();
        // X → 4 X and 3 F... : X_n = 4^n; F_{n+1} = 2F_n + 3X_n (F → FF), from F_0 = 0.
        let (mut x, mut f) = (1usize, 0usize);
        for n in 0..7 {
            let s = plant.expand(n).unwrap();
            assert_eq!((count(&s, 'X'), count(&s, 'F')), (x, f), "n = {n}");
            f = 2 * f + 3 * x;
            x *= 4;
        }
        for sys in SYSTEMS {
            let s = sys.expand(sys.iterations).unwrap();
            assert_eq!(count(&s, '['), count(&s, ']'), "{}", sys.name);
            if sys.three_d {
                assert!(turtle3(&s, sys.angle).is_ok());
            } else {
                assert_eq!(
                    turtle2(&s, sys.angle).unwrap().stack_left,
                    0,
                    "{}",
                    sys.name
                );
            }
        }
    }

    #[test]
    fn the_3d_turtle_keeps_an_orthonormal_frame_and_turns_as_table_18_2() {
        let (segs, t) = turtle3("+F", 90.0).unwrap();
        // Yaw left 90°: the heading becomes the old left (−x).
        assert!((segs[0].b - Vec3::NEG_X).length() < 1e-6);
        let (segs, _) = turtle3("&F", 90.0).unwrap();
        assert!(
            (segs[0].b - Vec3::NEG_Z).length() < 1e-6,
            "pitch down: {}",
            segs[0].b
        );
        let (segs, _) = turtle3("\\+F", 90.0).unwrap();
        // Rolled left, then yaw left goes toward the old up... (+z rolled by 90° about H).
        assert!((segs[0].b.length() - 1.0).abs() < 1e-6);
        assert!(segs[0].b.y.abs() < 1e-6);
        let (_, t2) = turtle3("|", 30.0).unwrap();
        assert!(
            (t2.frame.x_axis + Vec3::Y).length() < 1e-6,
            "| turns around"
        );
        let _ = t;
        let tree = find("tree-3d").unwrap();
        let s = tree.expand(4).unwrap();
        let (segs, end) = turtle3(&s, tree.angle).unwrap();
        assert_eq!(segs.len(), 5usize.pow(4));
        let f = end.frame;
        assert!((f.transpose() * f - Mat3::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|v| v.abs() < 1e-4));
        // Symbols other than turtle commands are ignored.
        assert_eq!(turtle2("FXYZ", 90.0).unwrap().segments.len(), 1);
        assert_eq!(
            turtle2("F]", 90.0).unwrap_err(),
            LError::UnbalancedPop { at: 1 }
        );
    }

    #[test]
    fn the_self_similar_curves_have_their_segment_counts() {
        for n in 0..5 {
            let p = find("peano").unwrap().expand(n).unwrap();
            assert_eq!(count(&p, 'F'), 9usize.pow(n) - 1, "Peano n = {n}");
            let h = find("hilbert").unwrap().expand(n).unwrap();
            assert_eq!(count(&h, 'F'), 4usize.pow(n) - 1, "Hilbert n = {n}");
        }
        // The Hilbert curve visits every cell of a 2^n grid once: its 4^n − 1 unit segments
        // join 4^n distinct points.
        let s = find("hilbert").unwrap().expand(4).unwrap();
        let d = turtle2(&s, 90.0).unwrap();
        let mut pts: Vec<(i32, i32)> = d
            .segments
            .iter()
            .flat_map(|[a, b]| [a, b])
            .map(|p| (p.x.round() as i32, p.y.round() as i32))
            .collect();
        pts.sort_unstable();
        pts.dedup();
        assert_eq!(pts.len(), 256);
    }

    #[test]
    fn stochastic_rules_follow_their_probabilities_and_the_seed() {
        let p = STOCHASTIC_PLANT;
        assert_eq!(
            p.expand(4, 9).unwrap(),
            p.expand(4, 9).unwrap(),
            "a seed fixes the plant"
        );
        assert_ne!(p.expand(4, 9).unwrap(), p.expand(4, 10).unwrap());
        // One rewrite of a long row of F's: each choice's share within 4 standard deviations.
        let row = Stochastic { axiom: "FFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFFF", ..p };
        let mut counts = [0usize; 3];
        for seed in 0..60 {
            let s = row.expand(1, seed).unwrap();
            // Choices are told apart by their brackets: both pairs, + only, − only.
            counts[0] += s.matches("F[+F]F[-F]F").count();
            let plus = s.matches("[+F]").count() - s.matches("F[+F]F[-F]F").count();
            let minus = s.matches("[-F]").count() - s.matches("F[+F]F[-F]F").count();
            counts[1] += plus;
            counts[2] += minus;
        }
        let n = 6000.0;
        for (k, pk) in [0.33f64, 0.33, 0.34].iter().enumerate() {
            let sd = (n * pk * (1.0 - pk)).sqrt();
            assert!((counts[k] as f64 - n * pk).abs() < 4.0 * sd, "{counts:?}");
        }
        let s = p.expand(5, 1).unwrap();
        assert_eq!(count(&s, '['), count(&s, ']'));
        assert_eq!(turtle2(&s, p.angle).unwrap().stack_left, 0);
    }

    #[test]
    fn jittered_steps_stay_within_their_bound() {
        let s = find("koch-island").unwrap().expand(2).unwrap();
        let plain = turtle2(&s, 90.0).unwrap();
        assert_eq!(
            turtle2_jittered(&s, 90.0, 0.0, 5).unwrap().segments,
            plain.segments
        );
        let j = turtle2_jittered(&s, 90.0, 0.2, 5).unwrap();
        assert_eq!(j.segments.len(), plain.segments.len());
        let mut differ = 0;
        for [a, b] in &j.segments {
            let l = (*b - *a).length();
            assert!((0.8 - 1e-5..=1.2 + 1e-5).contains(&l), "{l}");
            differ += ((l - 1.0).abs() > 1e-3) as u32;
        }
        assert!(differ > 100);
    }

    #[test]
    fn strings_are_bounded() {
        let k = find("koch-island").unwrap();
        assert!(matches!(k.expand(12), Err(LError::TooLong { .. })));
    }
}
