//! Blade-element layout of the outstretched wing (thesis §4.2.5, Fig 14; docs/model.md#planform).
//!
//! `N_j` equal-width elements of width `Δr = l*/N_j`; control point `j` at
//! mid-span `r_j = (j + ½) Δr` on the quarter-chord line (the y3 axis).
//! Elements with `r_j > w = (1 − h) l*` belong to the hand.

use super::bird::{Bird, Planform};

/// The blade elements of one outstretched wing.
#[derive(Debug, Clone, PartialEq)]
pub struct Elements {
    /// Spanwise position of each control point on the outstretched wing, `r_j` (m).
    pub span_m: Vec<f64>,
    /// Chord of each element `c_j` (m).
    pub chord_m: Vec<f64>,
    /// Element width `Δr` (m).
    pub width_m: f64,
    /// Number of arm elements `J_a`: elements `0..J_a` are arm, the rest hand.
    pub arm_count: usize,
    /// Wrist position `w` (m).
    pub wrist_m: f64,
}

impl Elements {
    /// Lay out `count` elements on `bird`'s wing, chords scaled so `Σ c_j Δr = S*`.
    pub fn new(bird: &Bird, count: usize) -> Elements {
        let length = bird.wing_length_m;
        let width = length / count as f64;
        let span_m: Vec<f64> = (0..count).map(|j| (j as f64 + 0.5) * width).collect();
        let shape: Vec<f64> = span_m
            .iter()
            .map(|&r| relative_chord(&bird.planform, r / length))
            .collect();
        let shape_area: f64 = shape.iter().sum::<f64>() * width;
        let scale = bird.wing_area_m2 / shape_area;
        let chord_m = shape.iter().map(|c| c * scale).collect();
        let wrist_m = bird.wrist_m();
        let arm_count = span_m.iter().take_while(|&&r| r <= wrist_m).count();
        Elements {
            span_m,
            chord_m,
            width_m: width,
            arm_count,
            wrist_m,
        }
    }

    /// Number of elements `N_j`.
    pub fn len(&self) -> usize {
        self.span_m.len()
    }

    /// True when there are no elements.
    pub fn is_empty(&self) -> bool {
        self.span_m.is_empty()
    }

    /// True when element `j` is on the hand (`r_j > w`).
    pub fn is_hand(&self, j: usize) -> bool {
        j >= self.arm_count
    }
}

/// Relative chord (unscaled) at span fraction `x = r / l*`.
pub fn relative_chord(planform: &Planform, x: f64) -> f64 {
    match planform {
        Planform::EllipticTip { taper_start } => {
            if x <= *taper_start {
                1.0
            } else {
                let u = (x - taper_start) / (1.0 - taper_start);
                (1.0 - u * u).max(0.0).sqrt()
            }
        }
        Planform::Table {
            span_fraction,
            relative_chord,
        } => interpolate(span_fraction, relative_chord, x),
    }
}

/// Area fraction of a planform, `k = ∫₀¹ c(x)/c(0) dx` (x = r/l*): the wing's
/// area over root chord × length (docs/species.md §3.5). The elliptic tip
/// gives `k = t + (1 − t) π/4`; a table is integrated by trapezoids.
pub fn area_fraction(planform: &Planform) -> f64 {
    match planform {
        Planform::EllipticTip { taper_start } => {
            taper_start + (1.0 - taper_start) * std::f64::consts::FRAC_PI_4
        }
        Planform::Table {
            span_fraction,
            relative_chord,
        } => {
            let area: f64 = span_fraction
                .windows(2)
                .zip(relative_chord.windows(2))
                .map(|(x, c)| 0.5 * (c[0] + c[1]) * (x[1] - x[0]))
                .sum();
            area / relative_chord.first().copied().unwrap_or(f64::NAN)
        }
    }
}

fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    match xs.iter().position(|&xi| xi >= x) {
        Some(0) => ys[0],
        Some(i) => {
            let t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
            ys[i - 1] + t * (ys[i] - ys[i - 1])
        }
        None => *ys.last().unwrap_or(&0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn element_areas_sum_to_the_wing_area() {
        let bird = Bird::pigeon();
        for n in [2, 7, 32, 64] {
            let el = Elements::new(&bird, n);
            let area: f64 = el.chord_m.iter().sum::<f64>() * el.width_m;
            assert!((area - bird.wing_area_m2).abs() < 1e-12, "n = {n}: {area}");
        }
    }

    #[test]
    fn pigeon_wrist_splits_arm_and_hand() {
        let el = Elements::new(&Bird::pigeon(), 32);
        // w = 0.26 l*: elements with r_j ≤ 0.0832 m are arm (mid-spans 0.005, 0.015, … 0.075).
        assert_eq!(el.arm_count, 8);
        assert!(el.span_m[el.arm_count] > el.wrist_m);
    }

    #[test]
    fn default_planform_is_constant_then_elliptic() {
        let p = Planform::default();
        assert_eq!(relative_chord(&p, 0.3), 1.0);
        assert_eq!(relative_chord(&p, 0.6), 1.0);
        let u: f64 = 0.5;
        assert!((relative_chord(&p, 0.8) - (1.0 - u * u).sqrt()).abs() < 1e-12);
        assert_eq!(relative_chord(&p, 1.0), 0.0);
    }

    #[test]
    fn area_fraction_of_the_default_planform() {
        // docs/species.md §3.5: k = 0.6 + 0.4 π/4 = 0.9142.
        let k = area_fraction(&Planform::default());
        assert!((k - 0.914_159_265).abs() < 1e-8, "{k}");
        let triangle = Planform::Table {
            span_fraction: vec![0.0, 1.0],
            relative_chord: vec![2.0, 0.0],
        };
        assert!((area_fraction(&triangle) - 0.5).abs() < 1e-15);
    }

    #[test]
    fn tabulated_planform_interpolates() {
        let p = Planform::Table {
            span_fraction: vec![0.0, 0.5, 1.0],
            relative_chord: vec![1.0, 1.0, 0.0],
        };
        assert!((relative_chord(&p, 0.75) - 0.5).abs() < 1e-12);
    }
}
