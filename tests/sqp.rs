//! Hock–Schittkowski and related test problems for the SQP solver, through
//! the public API only.
//!
//! Reference optima are from W. Hock & K. Schittkowski, *Test Examples for
//! Nonlinear Programming Codes* (1981). Unless stated otherwise the solver
//! runs with tol_optimality = 1e-7, tol_feasibility = 1e-9 and must report
//! `converged()`; x* is then checked to `X_TOL` = 1e-5 (∞-norm) and f* to
//! `F_TOL` = 1e-7·max(1, |f*|). For nondegenerate problems a KKT residual
//! of 1e-7 perturbs x by about that divided by the smallest curvature of
//! the reduced Hessian (≳ 1e-2 here), so 1e-5 is a defensible margin;
//! f converges quadratically in the x error, hence the tighter F_TOL.

use wingbeat::optimise::{
    minimise, EvalFailure, Evaluation, Polish, Problem, SqpResult, SqpSettings, StopReason,
};

const X_TOL: f64 = 1e-5;
const F_TOL: f64 = 1e-7;

/// A problem given by a closure returning (f, c).
struct Fun<F> {
    lower: Vec<f64>,
    upper: Vec<f64>,
    m: usize,
    f: F,
}

impl<F: Fn(&[f64]) -> (f64, Vec<f64>) + Sync> Problem for Fun<F> {
    fn dimension(&self) -> usize {
        self.lower.len()
    }
    fn equality_count(&self) -> usize {
        self.m
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (self.lower.clone(), self.upper.clone())
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, EvalFailure> {
        let (objective, constraints) = (self.f)(x);
        Ok(Evaluation {
            objective,
            constraints,
            warm_start: None,
        })
    }
}

fn free(n: usize) -> (Vec<f64>, Vec<f64>) {
    (vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n])
}

fn problem<F>(bounds: (Vec<f64>, Vec<f64>), m: usize, f: F) -> Fun<F> {
    Fun {
        lower: bounds.0,
        upper: bounds.1,
        m,
        f,
    }
}

fn settings() -> SqpSettings {
    SqpSettings::builder()
        .tol_optimality(1e-7)
        .tol_feasibility(1e-9)
        .build()
        .unwrap()
}

/// Solve and check against (x*, f*); returns the result for extra checks.
fn check<P: Problem>(
    name: &str,
    p: &P,
    x0: &[f64],
    xstar: &[f64],
    fstar: f64,
    xtol: f64,
) -> SqpResult {
    let r = minimise(p, x0, &settings());
    eprintln!(
        "{name}: stop {:?} it {} ev {} f {:.10} kkt {:.1e} feas {:.1e} diag {:?}",
        r.stop,
        r.iterations,
        r.evaluations,
        r.objective,
        r.kkt_residual,
        r.feasibility,
        r.diagnostics
    );
    assert!(r.converged(), "{name}: not converged: {r:?}");
    assert_eq!(r.stop, StopReason::Converged, "{name}");
    let dx =
        r.x.iter()
            .zip(xstar)
            .fold(0.0_f64, |a, (x, s)| a.max((x - s).abs()));
    assert!(dx <= xtol, "{name}: |x − x*|∞ = {dx:e}, x = {:?}", r.x);
    let df = (r.objective - fstar).abs();
    assert!(
        df <= F_TOL * fstar.abs().max(1.0),
        "{name}: |f − f*| = {df:e}"
    );
    r
}

#[test]
fn hs1_rosenbrock_with_inactive_bound() {
    let (mut lo, hi) = free(2);
    lo[1] = -1.5;
    let p = problem((lo, hi), 0, |x: &[f64]| {
        (
            100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2),
            vec![],
        )
    });
    check("HS1", &p, &[-2.0, 1.0], &[1.0, 1.0], 0.0, X_TOL);
}

#[test]
fn hs4_both_bounds_active() {
    let p = problem(
        (vec![1.0, 0.0], vec![f64::INFINITY; 2]),
        0,
        |x: &[f64]| ((x[0] + 1.0).powi(3) / 3.0 + x[1], vec![]),
    );
    let r = check("HS4", &p, &[1.125, 0.125], &[1.0, 0.0], 8.0 / 3.0, X_TOL);
    // both bounds active at lower side: ν = −∇f = (−4, −1)
    assert!(
        (r.bound_multipliers[0] + 4.0).abs() < 1e-5 && (r.bound_multipliers[1] + 1.0).abs() < 1e-5
    );
}

#[test]
fn hs5_bounded_interior_optimum() {
    let p = problem((vec![-1.5, -3.0], vec![4.0, 3.0]), 0, |x: &[f64]| {
        (
            (x[0] + x[1]).sin() + (x[0] - x[1]).powi(2) - 1.5 * x[0] + 2.5 * x[1] + 1.0,
            vec![],
        )
    });
    let pi3 = std::f64::consts::FRAC_PI_3;
    check(
        "HS5",
        &p,
        &[0.0, 0.0],
        &[0.5 - pi3, -0.5 - pi3],
        -(3f64.sqrt()) / 2.0 - pi3,
        X_TOL,
    );
}

#[test]
fn hs6() {
    let p = problem(free(2), 1, |x: &[f64]| {
        ((1.0 - x[0]).powi(2), vec![10.0 * (x[1] - x[0] * x[0])])
    });
    check("HS6", &p, &[-1.2, 1.0], &[1.0, 1.0], 0.0, X_TOL);
}

#[test]
fn hs7() {
    let p = problem(free(2), 1, |x: &[f64]| {
        let a = 1.0 + x[0] * x[0];
        (a.ln() - x[1], vec![a * a + x[1] * x[1] - 4.0])
    });
    check(
        "HS7",
        &p,
        &[2.0, 2.0],
        &[0.0, 3f64.sqrt()],
        -(3f64.sqrt()),
        X_TOL,
    );
}

/// HS26 has a degenerate (quartic) minimum: f ≈ |x − x*|⁴ along a curve,
/// so a KKT residual of 1e-7 only pins x to ≈ (1e-7)^{1/3} ≈ 5e-3; x is
/// checked to 2e-2 and f* to F_TOL.
#[test]
fn hs26_degenerate() {
    let p = problem(free(3), 1, |x: &[f64]| {
        (
            (x[0] - x[1]).powi(2) + (x[1] - x[2]).powi(4),
            vec![(1.0 + x[1] * x[1]) * x[0] + x[2].powi(4) - 3.0],
        )
    });
    check("HS26", &p, &[-2.6, 2.0, 2.0], &[1.0, 1.0, 1.0], 0.0, 2e-2);
}

#[test]
fn hs27() {
    let p = problem(free(3), 1, |x: &[f64]| {
        (
            0.01 * (x[0] - 1.0).powi(2) + (x[1] - x[0] * x[0]).powi(2),
            vec![x[0] + x[2] * x[2] + 1.0],
        )
    });
    check("HS27", &p, &[2.0, 2.0, 2.0], &[-1.0, 1.0, 0.0], 0.04, X_TOL);
}

#[test]
fn hs39() {
    let p = problem(free(4), 2, |x: &[f64]| {
        (
            -x[0],
            vec![
                x[1] - x[0].powi(3) - x[2] * x[2],
                x[0] * x[0] - x[1] - x[3] * x[3],
            ],
        )
    });
    check("HS39", &p, &[2.0; 4], &[1.0, 1.0, 0.0, 0.0], -1.0, X_TOL);
}

#[test]
fn hs40() {
    let p = problem(free(4), 3, |x: &[f64]| {
        (
            -x[0] * x[1] * x[2] * x[3],
            vec![
                x[0].powi(3) + x[1] * x[1] - 1.0,
                x[0] * x[0] * x[3] - x[2],
                x[3] * x[3] - x[1],
            ],
        )
    });
    let xs = [
        2f64.powf(-1.0 / 3.0),
        2f64.powf(-0.5),
        2f64.powf(-11.0 / 12.0),
        2f64.powf(-0.25),
    ];
    check("HS40", &p, &[0.8; 4], &xs, -0.25, X_TOL);
}

#[test]
fn hs48_linear_equalities() {
    let p = problem(free(5), 2, |x: &[f64]| {
        (
            (x[0] - 1.0).powi(2) + (x[1] - x[2]).powi(2) + (x[3] - x[4]).powi(2),
            vec![
                x.iter().sum::<f64>() - 5.0,
                x[2] - 2.0 * (x[3] + x[4]) + 3.0,
            ],
        )
    });
    check(
        "HS48",
        &p,
        &[3.0, 5.0, -3.0, 2.0, -2.0],
        &[1.0; 5],
        0.0,
        X_TOL,
    );
}

/// HS71 with its inequality x₁x₂x₃x₄ ≥ 25 written as an equality: the
/// inequality is active at the published optimum (with a positive
/// multiplier), so x* and f* are unchanged. x₁ sits on its lower bound.
fn hs71() -> Fun<impl Fn(&[f64]) -> (f64, Vec<f64>) + Sync> {
    problem((vec![1.0; 4], vec![5.0; 4]), 2, |x: &[f64]| {
        (
            x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2],
            vec![
                x[0] * x[1] * x[2] * x[3] - 25.0,
                x.iter().map(|v| v * v).sum::<f64>() - 40.0,
            ],
        )
    })
}

const HS71_X: [f64; 4] = [1.0, 4.742_999_4, 3.821_150_3, 1.379_408_2];
const HS71_F: f64 = 17.014_017_3;

/// The published x* has 8 significant digits, so x is checked to 1e-6 and
/// f* (published to 9 digits) to 1e-7·|f*|.
#[test]
fn hs71_equality_variant() {
    let r = check(
        "HS71",
        &hs71(),
        &[1.0, 5.0, 5.0, 1.0],
        &HS71_X,
        HS71_F,
        1e-6,
    );
    assert!(r.bound_multipliers[0] < 0.0, "x₁ rests on its lower bound");
}

/// Minimiser of f(cos θ, sin θ) on [a, b] (assumed unimodal there) by
/// golden-section search to 1e-13 in θ.
fn circle_reference(f: impl Fn(f64, f64) -> f64, mut a: f64, mut b: f64) -> [f64; 2] {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    while b - a > 1e-13 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c.cos(), c.sin()) < f(d.cos(), d.sin()) {
            b = d;
        } else {
            a = c;
        }
    }
    let t = 0.5 * (a + b);
    [t.cos(), t.sin()]
}

/// Rosenbrock on the unit circle x² + y² = 1, which has two local minima:
/// near (0.786, 0.618) (f ≈ 0.0457, global) and near (−0.784, 0.621)
/// (f ≈ 3.186). References by golden section on θ ∈ [0.3, 1.2] and
/// [1.8, 2.8]. From (0, 0) the Jacobian vanishes, so the first step must
/// come from the elastic QP; from (−1.2, 1) the solver reaches the other
/// local minimum.
#[test]
fn rosenbrock_on_circle() {
    let rosen = |x: f64, y: f64| (1.0 - x).powi(2) + 100.0 * (y - x * x).powi(2);
    let p = problem(free(2), 1, |x: &[f64]| {
        (rosen(x[0], x[1]), vec![x[0] * x[0] + x[1] * x[1] - 1.0])
    });
    let global = circle_reference(rosen, 0.3, 1.2);
    let r = check(
        "Rosenbrock circle",
        &p,
        &[0.0, 0.0],
        &global,
        rosen(global[0], global[1]),
        X_TOL,
    );
    assert!(r.diagnostics.elastic_steps >= 1);
    let local = circle_reference(rosen, 1.8, 2.8);
    check(
        "Rosenbrock circle (far)",
        &p,
        &[-1.2, 1.0],
        &local,
        rosen(local[0], local[1]),
        X_TOL,
    );
}

/// Rosenbrock on x ≤ 0.5: the bound is active at x* = (0.5, 0.25), f* = 0.25,
/// with multiplier ν₁ = −∂f/∂x = 1.
#[test]
fn rosenbrock_with_active_box() {
    let p = problem((vec![-2.0, -2.0], vec![0.5, 2.0]), 0, |x: &[f64]| {
        (
            (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2),
            vec![],
        )
    });
    let r = check(
        "Rosenbrock box",
        &p,
        &[-1.2, 1.0],
        &[0.5, 0.25],
        0.25,
        X_TOL,
    );
    assert!(
        (r.bound_multipliers[0] - 1.0).abs() < 1e-5,
        "{:?}",
        r.bound_multipliers
    );
}

/// Polishing (`SqpSettings::polish`) on HS71: with loose tolerances the run
/// stops at its first converged iterate; polished, it goes on from that
/// very iterate (a polish of no iterations reports it bit for bit) to the
/// tight tolerances and the reference optimum.
#[test]
fn polishing_goes_on_from_the_first_converged_iterate_to_the_optimum() {
    let loose = SqpSettings::builder()
        .tol_optimality(1e-2)
        .tol_feasibility(1e-3)
        .build()
        .unwrap();
    let polish = |max_iterations| Polish {
        tol_optimality: 1e-8,
        tol_feasibility: 1e-10,
        max_iterations,
    };
    let polished = |max_iterations| SqpSettings {
        polish: Some(polish(max_iterations)),
        ..loose.clone()
    };
    let p = hs71();
    let x0 = [1.0, 5.0, 5.0, 1.0];
    let first = minimise(&p, &x0, &loose);
    assert_eq!(first.stop, StopReason::Converged);
    let none = minimise(&p, &x0, &polished(0));
    assert_eq!(
        (none.x, none.stop),
        (first.x.clone(), StopReason::Converged)
    );
    let r = minimise(&p, &x0, &polished(50));
    assert_eq!(r.stop, StopReason::Converged);
    assert!(r.kkt_residual <= 1e-8 && r.feasibility <= 1e-10, "{r:?}");
    assert!(r.iterations > first.iterations, "{r:?}");
    let dx = |x: &[f64]| {
        x.iter()
            .zip(&HS71_X)
            .fold(0.0_f64, |a, (x, s)| a.max((x - s).abs()))
    };
    assert!(
        dx(&r.x) <= 1e-6 && dx(&r.x) < dx(&first.x),
        "{:?} {:?}",
        r.x,
        first.x
    );
    assert!(
        (r.objective - HS71_F).abs() <= F_TOL * HS71_F,
        "{}",
        r.objective
    );
}

/// A polish that cannot reach its tolerances reports the last iterate that
/// met the run's own, as converged: f = |x − 0.3| + x² on [−1, 2] has its
/// minimum on the kink, where central differences give a KKT residual of
/// up to 1 (0 only within the stencil), so 1e-14 is out of reach while the
/// run's 0.9 is not.
#[test]
fn a_polish_short_of_its_tolerance_reports_the_last_converged_iterate() {
    let p = problem((vec![-1.0], vec![2.0]), 0, |x: &[f64]| {
        ((x[0] - 0.3).abs() + x[0] * x[0], vec![])
    });
    let loose = SqpSettings::builder().tol_optimality(0.9).build().unwrap();
    let polished = SqpSettings {
        polish: Some(Polish {
            tol_optimality: 1e-14,
            tol_feasibility: 1e-14,
            max_iterations: 40,
        }),
        ..loose.clone()
    };
    let first = minimise(&p, &[1.7], &loose);
    let r = minimise(&p, &[1.7], &polished);
    eprintln!("first {first:?}\npolished {r:?}");
    assert_eq!(
        (&first.stop, &r.stop),
        (&StopReason::Converged, &StopReason::Converged)
    );
    assert!(r.kkt_residual <= 0.9 && r.kkt_residual > 1e-14, "{r:?}");
    assert!(r.iterations > first.iterations, "{r:?}");
    assert!(
        (r.x[0] - 0.3).abs() <= (first.x[0] - 0.3).abs().max(1e-6),
        "{r:?}"
    );
}
