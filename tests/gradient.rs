//! `WingModel::evaluate_with_gradient` against central differences of
//! `WingModel::evaluate`.
//!
//! Each derivative is compared with the central difference `D(h)` at a step
//! `h` per variable (below), evaluated with the momentum iteration converged
//! to |Δv| < 1e-13 m/s. The difference's own error is estimated from a
//! second step: `D(h) − D(2h) ≈ −3 h² y‴/6`, so `|D(h) − D(2h)|` bounds the
//! truncation error of `D(h)` with a factor of three to spare. The
//! tolerance is that, plus the rounding and iteration noise of a difference
//! quotient, `2 · 1e-13 · |∂y/∂v| / h` (taken as `1e-12 |y| / h`), plus
//! 1e-7 of the derivative's scale for the gradient's own rounding.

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

/// Central difference of the outputs along variable `i` with step `h`;
/// one-sided (second order) where `x ± 2h` would leave the range.
fn difference(
    model: &WingModel,
    x: &Point,
    i: usize,
    h: f64,
    variant: Variant,
    range: (f64, f64),
) -> [f64; 3] {
    let at = |d: f64| {
        let mut p = *x;
        p[i] += d;
        outputs(model, &p, variant)
    };
    let stencil: Vec<(f64, f64)> = if x[i] - 2.0 * h < range.0 {
        vec![(0.0, -1.5), (h, 2.0), (2.0 * h, -0.5)]
    } else if x[i] + 2.0 * h > range.1 {
        vec![(0.0, 1.5), (-h, -2.0), (-2.0 * h, 0.5)]
    } else {
        vec![(h, 0.5), (-h, -0.5)]
    };
    let mut d = [0.0; 3];
    for (offset, weight) in stencil {
        let y = at(offset);
        for o in 0..3 {
            d[o] += weight * y[o] / h;
        }
    }
    d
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
        let h = STEPS[i];
        let d1 = difference(&model, &x, i, h, variant, RANGES[i]);
        let d2 = difference(&model, &x, i, 2.0 * h, variant, RANGES[i]);
        for o in 0..3 {
            let scale = exact[o][i].abs().max(d1[o].abs());
            let tolerance =
                3.0 * (d1[o] - d2[o]).abs() + 1e-12 * y[o].abs().max(1.0) / h + 1e-7 * scale;
            if !(d1[o].is_finite() && d2[o].is_finite()) {
                return None;
            }
            let ratio = (exact[o][i] - d1[o]).abs() / tolerance;
            if ratio > 1.0 {
                eprintln!(
                    "{x:?} {variant}: output {o} ∂/∂x{i}: gradient {:e}, difference {:e} (2h: {:e}), tolerance {tolerance:e}",
                    exact[o][i], d1[o], d2[o]
                );
            }
            worst = worst.max(ratio);
        }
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
            let d = difference(&model, &x, i, h, Variant::Full, RANGES[i]);
            let exact = [g.power_w[i], g.fx_residual_n[i], g.fz_residual_n[i]];
            (0..3)
                .map(|o| (exact[o] - d[o]).abs() / (1e-5 * d[o].abs().max(1e-3)))
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    assert!(worst <= 1.0, "{worst}");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]
    #[test]
    fn gradient_matches_central_differences_over_the_optimiser_bounds(
        f in 1.0f64..40.0, phi in 5.0f64..75.0, theta in 0.0f64..90.0, gamma in -90.0f64..0.0,
        e in 0.0f64..1.0, td in 0.3f64..0.7, v in 0.0f64..25.0,
    ) {
        // The phase transform is piecewise in T_d: a kink where a time point
        // n/N_t falls on the end of the downstroke (module doc of
        // `model::gradient`); differences within their stencil of it mix
        // the two sides.
        let n_t = 64.0;
        prop_assume!(((td * n_t).round() - td * n_t).abs() / n_t > 4.0 * STEPS[5]);
        // ∂/∂T_d is left out here: it is known to be wrong in parts of the
        // bounds (`exact_downstroke_ratio_derivative_off_away_from_table4`).
        let worst = check_variables(
            [f, phi, theta, gamma, e, td, v],
            Variant::Full,
            Resolution { elements: 8, timesteps: 64 },
            &[0, 1, 2, 3, 4, 6],
        );
        prop_assume!(worst.is_some());
        prop_assert!(worst.unwrap() <= 1.0, "{worst:?}");
    }
}

/// Known bug (found by the property test above in CI, 2026-12-15): the
/// exact ∂P/∂T_d differs from central differences by ~10 % at this point
/// (174.4 against 159.2 W per unit T_d; the differences at h and 2h agree
/// to 1.3 %), although T_d·N_t = 35.1 is far from a kink of the phase
/// transform. Exact derivatives are therefore not the search's default
/// (`search.derivatives = finite-difference`, docs/performance.md). Run
/// with `--ignored` when working on `model::gradient`.
#[test]
#[ignore = "known bug: the exact T_d derivative is off here (docs/performance.md)"]
fn exact_downstroke_ratio_derivative_off_away_from_table4() {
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
    let worst = check_variables(x, Variant::Full, coarse, &[5]).unwrap();
    assert!(worst <= 1.0, "{worst}");
}
