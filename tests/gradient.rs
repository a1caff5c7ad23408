//! `WingModel::evaluate_with_gradient` against differences of
//! `WingModel::evaluate`.
//!
//! Each derivative is compared with the central difference `D(h)` at a step
//! `h` per variable (below), evaluated with the momentum iteration converged
//! to |Δv| < 1e-13 m/s. The difference's own error is estimated from a
//! second step: `D(h) − D(2h) ≈ −3 h² y‴/6`, so `|D(h) − D(2h)|` bounds the
//! truncation error of `D(h)` with a factor of three to spare. The
//! tolerance is that, plus the rounding and iteration noise of a difference
//! quotient, `2 · 1e-13 · |∂y/∂v| / h` (taken as `1e-12 |y| / h` per unit
//! of the stencil's weights), plus 1e-7 of the derivative's scale for the
//! gradient's own rounding.
//!
//! # Kinks
//!
//! The model is only piecewise smooth: the power has `|·|` per time point
//! (eqs 22–25), and the phase transform has a branch per time point
//! (`model::gradient`'s module doc). Kinks lie on surfaces all over the
//! bounds, e.g. in `T_d` wherever the bottom of the stroke falls midway
//! between two time points, so that the elevation's central difference
//! (eq 39) vanishes there: at `T_d = (m − 1)/(N_t − 2)`. A central
//! difference whose stencil straddles one mixes the slopes of its two
//! sides, however well `D(h)` and `D(2h)` agree, and is no reference. So
//! where the central difference disagrees, the check falls back to
//! one-sided (second-order) differences from each side at `h/10` and
//! `h/100`, with their own error estimates: a stencil that reaches no kink
//! then measures the derivative on its side, which is the exact gradient's
//! (a wrong derivative matches neither side).

use proptest::prelude::*;
use wingbeat::model::*;

/// Steps: f (Hz), Φ, Θ, γ (degrees), E, T_d, V (m/s).
const STEPS: [f64; 7] = [1e-3, 1e-3, 1e-3, 1e-3, 1e-5, 1e-5, 1e-3];

type Point = [f64; 7];

fn split(x: &Point) -> (Kinematics, FlightCondition) {
    (
        Kinematics {
            frequency_hz: x[0],
            elevation_deg: x[1],
            pronation_deg: x[2],
            stroke_plane_deg: x[3],
            extension: x[4],
            downstroke_ratio: x[5],
        },
        FlightCondition::level(x[6]),
    )
}

fn outputs(model: &WingModel, x: &Point, variant: Variant) -> [f64; 3] {
    let (k, c) = split(x);
    let e = model
        .evaluate(
            &k,
            &c,
            &EvalOptions {
                variant,
                momentum_tolerance_ms: 1e-13,
                ..EvalOptions::default()
            },
        )
        .unwrap();
    if !e.converged {
        // Rare (near the smallest-root fold of momentum theory): no
        // difference quotient to compare with.
        return [f64::NAN; 3];
    }
    [e.power_w, e.fx_residual_n(), e.fz_residual_n()]
}

/// Which points a difference quotient takes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Stencil {
    /// `x ± h`; one-sided where `x ± 2h` would leave the range.
    Central,
    /// `x, x + h, x + 2h` (second order).
    Forward,
    /// `x, x − h, x − 2h` (second order).
    Backward,
}

/// Offsets (in units of `h`) and weights of each stencil.
const FORWARD: [(f64, f64); 3] = [(0.0, -1.5), (1.0, 2.0), (2.0, -0.5)];
const BACKWARD: [(f64, f64); 3] = [(0.0, 1.5), (-1.0, -2.0), (-2.0, 0.5)];
const CENTRAL: [(f64, f64); 2] = [(1.0, 0.5), (-1.0, -0.5)];

/// The difference quotient of the outputs along variable `i` with step `h`,
/// and the sum of its weights' magnitudes (for its rounding noise).
fn difference(
    model: &WingModel,
    x: &Point,
    i: usize,
    h: f64,
    variant: Variant,
    stencil: Stencil,
) -> ([f64; 3], f64) {
    let range = RANGES[i];
    let weights: &[(f64, f64)] = match stencil {
        Stencil::Central if x[i] - 2.0 * h < range.0 => &FORWARD,
        Stencil::Central if x[i] + 2.0 * h > range.1 => &BACKWARD,
        Stencil::Central => &CENTRAL,
        Stencil::Forward => &FORWARD,
        Stencil::Backward => &BACKWARD,
    };
    let mut d = [0.0; 3];
    for &(offset, weight) in weights {
        let mut p = *x;
        p[i] += offset * h;
        let y = outputs(model, &p, variant);
        for o in 0..3 {
            d[o] += weight * y[o] / h;
        }
    }
    (d, weights.iter().map(|(_, w)| w.abs()).sum())
}

const RANGES: [(f64, f64); 7] = [
    (0.0, 500.0),
    (0.0, 90.0),
    (-90.0, 90.0),
    (-180.0, 90.0),
    (0.0, 1.0),
    (0.05, 0.95),
    (0.0, 100.0),
];

/// Largest ratio of |gradient − difference| to the tolerance (module doc);
/// `None` where an evaluation of the differences did not converge.
fn check(x: Point, variant: Variant, resolution: Resolution) -> Option<f64> {
    check_variables(x, variant, resolution, &[0, 1, 2, 3, 4, 5, 6])
}

/// As [`check`], over the derivatives by the variables `variables` only.
fn check_variables(
    x: Point,
    variant: Variant,
    resolution: Resolution,
    variables: &[usize],
) -> Option<f64> {
    let model = WingModel::new(&Bird::pigeon(), resolution).unwrap();
    let (k, c) = split(&x);
    let options = EvalOptions {
        variant,
        momentum_tolerance_ms: 1e-13,
        ..EvalOptions::default()
    };
    let (e, g) = model.evaluate_with_gradient(&k, &c, &options).unwrap();
    let y = [e.power_w, e.fx_residual_n(), e.fz_residual_n()];
    let exact = [g.power_w, g.fx_residual_n, g.fz_residual_n];
    let mut worst: f64 = 0.0;
    for &i in variables {
        let column = [exact[0][i], exact[1][i], exact[2][i]];
        let compare = |h: f64, stencil: Stencil| -> Option<f64> {
            let (d1, weights) = difference(&model, &x, i, h, variant, stencil);
            let (d2, _) = difference(&model, &x, i, 2.0 * h, variant, stencil);
            let mut ratio: f64 = 0.0;
            for o in 0..3 {
                if !(d1[o].is_finite() && d2[o].is_finite()) {
                    return None;
                }
                let scale = column[o].abs().max(d1[o].abs());
                let tolerance = 3.0 * (d1[o] - d2[o]).abs()
                    + weights * 1e-12 * y[o].abs().max(1.0) / h
                    + 1e-7 * scale;
                let r = (column[o] - d1[o]).abs() / tolerance;
                if r > 1.0 {
                    eprintln!(
                        "{x:?} {variant} {stencil:?} h = {h:e}: output {o} ∂/∂x{i}: gradient {:e}, difference {:e} (2h: {:e}), tolerance {tolerance:e}",
                        column[o], d1[o], d2[o]
                    );
                }
                ratio = ratio.max(r);
            }
            Some(ratio)
        };
        let h = STEPS[i];
        let mut ratio = compare(h, Stencil::Central)?;
        // A kink within the stencil (module doc): one-sided from each side,
        // nearer; the best of them.
        if ratio > 1.0 {
            for (h, stencil) in [
                (h / 10.0, Stencil::Forward),
                (h / 10.0, Stencil::Backward),
                (h / 100.0, Stencil::Forward),
                (h / 100.0, Stencil::Backward),
            ] {
                let inside = match stencil {
                    Stencil::Forward => x[i] + 2.0 * h <= RANGES[i].1,
                    _ => x[i] - 2.0 * h >= RANGES[i].0,
                };
                if inside {
                    ratio = ratio.min(compare(h, stencil)?);
                }
            }
        }
        worst = worst.max(ratio);
    }
    Some(worst)
}

#[test]
fn gradient_matches_central_differences_at_table4() {
    let table4 = [9.15, 55.0, 17.2, -15.5, 0.37, 0.5, 12.1];
    for resolution in [
        Resolution::default(),
        Resolution {
            elements: 8,
            timesteps: 64,
        },
    ] {
        for variant in Variant::ALL {
            let worst = check(table4, variant, resolution).unwrap();
            assert!(worst <= 1.0, "{variant} {resolution:?}: {worst}");
        }
    }
}

#[test]
fn gradient_matches_differences_at_the_edges_of_the_ranges() {
    let coarse = Resolution {
        elements: 8,
        timesteps: 64,
    };
    let base = [9.15, 55.0, 17.2, -15.5, 0.37, 0.5, 12.1];
    let with = |i: usize, value: f64| {
        let mut x = base;
        x[i] = value;
        x
    };
    for (name, x) in [
        // E → 1: the retraction power's factor ẏ2 ∝ (1 − E) → 0; at E = 1
        // exactly the one-sided derivative (the difference is one-sided there).
        ("E = 0.999", with(4, 0.999)),
        ("E = 1", with(4, 1.0)),
        // f → 0⁺: smooth for f > 0 (flapping velocities and power ∝ f).
        ("f = 0.05 Hz", with(0, 0.05)),
        // Φ = 0: φ̇ ≡ 0, one-sided in Φ.
        ("Φ = 0", with(1, 0.0)),
        // T_d = 0.5 (the base): turning points on time points, zero to
        // rounding; T_d off 0.5 moves them between time points.
        ("T_d = 0.63", with(5, 0.63)),
        // Hover and a horizontal stroke plane.
        ("V = 0", with(6, 0.0)),
    ] {
        for variant in [Variant::Full, Variant::InertiaOnly] {
            let worst = check(x, variant, coarse).unwrap();
            assert!(worst <= 1.0, "{name} {variant}: {worst}");
        }
    }
}

#[test]
fn held_wing_gradient_is_the_held_wings() {
    // f = 0: the wing is held at τ = 0 (a different branch from any f > 0):
    // ∂/∂f = 0, and the other derivatives are the held wing's.
    let model = WingModel::new(
        &Bird::pigeon(),
        Resolution {
            elements: 8,
            timesteps: 64,
        },
    )
    .unwrap();
    let x = [0.0, 30.0, 10.0, -20.0, 0.6, 0.5, 12.0];
    let (k, c) = split(&x);
    let (_, g) = model
        .evaluate_with_gradient(&k, &c, &EvalOptions::default())
        .unwrap();
    assert_eq!(g.power_w[0], 0.0);
    assert_eq!(g.fx_residual_n[0], 0.0);
    let worst = (1..7)
        .map(|i| {
            let h = STEPS[i];
            let (d, _) = difference(&model, &x, i, h, Variant::Full, Stencil::Central);
            let exact = [g.power_w[i], g.fx_residual_n[i], g.fz_residual_n[i]];
            (0..3)
                .map(|o| (exact[o] - d[o]).abs() / (1e-5 * d[o].abs().max(1e-3)))
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    assert!(worst <= 1.0, "{worst}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]
    #[test]
    fn gradient_matches_differences_over_the_optimiser_bounds(
        f in 1.0f64..40.0, phi in 5.0f64..75.0, theta in 0.0f64..90.0, gamma in -90.0f64..0.0,
        e in 0.0f64..1.0, td in 0.3f64..0.7, v in 0.0f64..25.0,
    ) {
        let worst = check(
            [f, phi, theta, gamma, e, td, v],
            Variant::Full,
            Resolution { elements: 8, timesteps: 64 },
        );
        prop_assume!(worst.is_some());
        prop_assert!(worst.unwrap() <= 1.0, "{worst:?}");
    }
}

/// Regression (the property test flagged it in CI, 2026-12-15, and it was
/// taken for a wrong exact `∂P/∂T_d`): at this point the central
/// difference of the power by `T_d` at h = 1e-5 is 159.2 W per unit
/// against the exact 174.4, because the point is 2.1e-6 above a kink of the
/// model, `T_d = 34/62 = (m − 1)/(N_t − 2)` with m = 35: there the bottom of
/// the stroke lies midway between time points 34 and 36, the elevation's
/// central difference φ̇ (eq 39) at time point 35 vanishes and `|φ̇ …|` in
/// the rotation power (eq 22) turns. The slopes are 135.6 below and 174.4
/// above it; the exact derivative is the one above, and the checker's
/// one-sided fallback (module doc) finds it.
#[test]
fn central_difference_straddling_a_power_kink_in_downstroke_ratio() {
    let x = [
        25.071598242905914,
        31.632332050234744,
        78.58600218110065,
        -47.51118450528069,
        0.5753624864422565,
        0.5483892455034995,
        9.66020670781419,
    ];
    let coarse = Resolution {
        elements: 8,
        timesteps: 64,
    };
    let model = WingModel::new(&Bird::pigeon(), coarse).unwrap();
    let kink = 34.0 / 62.0;
    let slope = |stencil: Stencil, at: f64| {
        let mut p = x;
        p[5] = at;
        difference(&model, &p, 5, 2e-7, Variant::Full, stencil).0[0]
    };
    let (below, above) = (
        slope(Stencil::Backward, kink - 1e-6),
        slope(Stencil::Forward, kink + 1e-6),
    );
    assert!(x[5] - kink > 0.0 && x[5] - kink < 3e-6, "{}", x[5] - kink);
    // The kink: the slopes of its two sides.
    assert!((below - 135.6).abs() < 0.1, "below the kink: {below}");
    assert!((above - 174.4).abs() < 0.1, "above the kink: {above}");
    // The central difference at the property test's step straddles it.
    let (central, _) = difference(&model, &x, 5, STEPS[5], Variant::Full, Stencil::Central);
    assert!((central[0] - 159.2).abs() < 0.1, "{}", central[0]);
    // The exact derivative is the slope on the point's side, and every
    // derivative passes the checker.
    let (k, c) = split(&x);
    let options = EvalOptions {
        momentum_tolerance_ms: 1e-13,
        ..EvalOptions::default()
    };
    let (_, g) = model.evaluate_with_gradient(&k, &c, &options).unwrap();
    assert!(
        (g.power_w[5] - above).abs() < 1e-3 * above,
        "{}",
        g.power_w[5]
    );
    let worst = check(x, Variant::Full, coarse).unwrap();
    assert!(worst <= 1.0, "{worst}");
}
