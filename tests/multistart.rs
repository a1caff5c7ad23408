//! Multi-start behaviour on problems shaped like the real use: variables
//! scaled into [0, 1], a few equalities in "newton" units, every centre of
//! a [`mesh_points`] mesh as a start. These check robustness (every run
//! ends cleanly, well inside the limits, and nearly all converge), not
//! accuracy (see `tests/sqp.rs`).

use wingbeat::optimise::{
    mesh_points, minimise, EvalFailure, Evaluation, Problem, SqpResult, SqpSettings, StopReason,
};

/// Objective in scaled variables u ∈ [0, 1]ⁿ, with (f, c) from a closure.
struct Scaled<F> {
    n: usize,
    m: usize,
    f: F,
}

impl<F: Fn(&[f64]) -> (f64, Vec<f64>) + Sync> Problem for Scaled<F> {
    fn dimension(&self) -> usize {
        self.n
    }
    fn equality_count(&self) -> usize {
        self.m
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0; self.n], vec![1.0; self.n])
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

const HS71_X: [f64; 4] = [1.0, 4.742_999_4, 3.821_150_3, 1.379_408_2];
const HS71_F: f64 = 17.014_017_3;

fn settings() -> SqpSettings {
    SqpSettings::builder()
        .tol_optimality(1e-7)
        .tol_feasibility(1e-9)
        .build()
        .unwrap()
}

/// Summary line for the test log.
fn summary(name: &str, results: &[SqpResult]) -> usize {
    let conv = results.iter().filter(|r| r.converged()).count();
    let k = results.len().max(1);
    eprintln!(
        "{name}: {conv}/{} converged, mean {} iterations, {} evaluations, max {} evaluations",
        results.len(),
        results.iter().map(|r| r.iterations).sum::<usize>() / k,
        results.iter().map(|r| r.evaluations).sum::<usize>() / k,
        results.iter().map(|r| r.evaluations).max().unwrap_or(0)
    );
    for r in results {
        assert!(r.iterations < 60 && r.evaluations < 1000, "{r:?}");
    }
    conv
}

/// HS71 (equality variant, see `tests/sqp.rs`) rescaled to u ∈ [0, 1]⁴,
/// x = 1 + 4u, from all 81 centres of a 3⁴ mesh. At least 95 % must
/// converge; every converged run that reaches the global objective (to
/// 1e-4) must match x* to 1e-5.
#[test]
fn hs71_scaled_multistart() {
    let p = Scaled {
        n: 4,
        m: 2,
        f: |u: &[f64]| {
            let x: Vec<f64> = u.iter().map(|v| 1.0 + 4.0 * v).collect();
            (
                x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2],
                vec![
                    x[0] * x[1] * x[2] * x[3] - 25.0,
                    x.iter().map(|v| v * v).sum::<f64>() - 40.0,
                ],
            )
        },
    };
    let results: Vec<SqpResult> = mesh_points(&[0.0; 4], &[1.0; 4], 3)
        .iter()
        .map(|x0| minimise(&p, x0, &settings()))
        .collect();
    let conv = summary("HS71 scaled", &results);
    assert!(conv * 100 >= 95 * results.len(), "{conv}/{}", results.len());
    let mut global = 0;
    for r in results.iter().filter(|r| r.converged()) {
        if (r.objective - HS71_F).abs() < 1e-4 {
            global += 1;
            let x: Vec<f64> = r.x.iter().map(|v| 1.0 + 4.0 * v).collect();
            let dx = x
                .iter()
                .zip(&HS71_X)
                .fold(0.0_f64, |a, (p, q)| a.max((p - q).abs()));
            assert!(dx < 1e-5, "{x:?}");
        }
    }
    assert!(global >= 1);
}

/// Six variables, two nonlinear equalities scaled ×10 (like forces), from
/// all 64 centres of a 2⁶ mesh; at least 95 % must converge.
#[test]
fn six_variables_two_equalities() {
    let p = Scaled {
        n: 6,
        m: 2,
        f: |u: &[f64]| {
            let f = (0..6)
                .map(|i| (1.0 + i as f64) * (u[i] - 0.15 * i as f64).powi(2))
                .sum::<f64>()
                + 0.3 * (3.0 * u[0] + u[3]).sin() * u[5];
            let c1 = u.iter().map(|v| v * v).sum::<f64>() - 1.5;
            let c2 = u[0] * u[1] - u[2] + 0.2;
            (f, vec![10.0 * c1, 10.0 * c2])
        },
    };
    let results: Vec<SqpResult> = mesh_points(&[0.0; 6], &[1.0; 6], 2)
        .iter()
        .map(|x0| minimise(&p, x0, &settings()))
        .collect();
    let conv = summary("6 variables × 2 equalities", &results);
    assert!(conv * 100 >= 95 * results.len(), "{conv}/{}", results.len());
}

/// A deliberately wavy, multimodal objective (5 variables, 2 equalities
/// with g = 9.81 scaling, many local minima, optima on bounds) from all 243
/// centres of a 3⁵ mesh; at least 90 % must converge (to some local
/// minimum).
#[test]
fn wavy_multimodal() {
    let p = Scaled {
        n: 5,
        m: 2,
        f: |u: &[f64]| {
            let f = (0..5)
                .map(|i| (7.0 * u[i] + i as f64).sin() + 2.0 * u[i] * u[i])
                .sum::<f64>()
                + (9.0 * u[0] * u[4]).cos();
            (
                f,
                vec![
                    9.81 * (u[0] + u[1] * u[2] - 0.7),
                    9.81 * (u[3] * u[3] - u[4] + 0.1 * (5.0 * u[0]).sin()),
                ],
            )
        },
    };
    let results: Vec<SqpResult> = mesh_points(&[0.0; 5], &[1.0; 5], 3)
        .iter()
        .map(|x0| minimise(&p, x0, &settings()))
        .collect();
    let conv = summary("wavy", &results);
    assert!(conv * 100 >= 90 * results.len(), "{conv}/{}", results.len());
}

/// A degenerate problem: the objective and a constraint depend on u₃, u₄
/// only through u₃u₄ (non-isolated minima), and at some minima u₃ = u₄ = 0
/// with vanishing bound multipliers. Runs may legitimately fail to certify
/// tol_optimality = 1e-7 there, but must stop cleanly and early
/// (Converged, StepTooSmall or Stalled, under 60 iterations), and at
/// least half must converge (41 of 64 did when this was written); the
/// others must have KKT residuals below 1e-5 (worst seen 8e-6).
#[test]
fn degenerate_problem_stops_early() {
    let p = Scaled {
        n: 6,
        m: 2,
        f: |u: &[f64]| {
            let f = 50.0 * (u[0] - u[1] * u[1]).powi(2)
                + (1.0 - u[2]).powi(2)
                + (4.0 * u[3] * u[4]).sin()
                + 10.0 * (u[5] - 0.3).powi(4);
            (
                f,
                vec![
                    19.62 * (u[0] * u[5] + u[2] - 0.9),
                    19.62 * (u[1] - u[3] * u[4] - 0.1),
                ],
            )
        },
    };
    let results: Vec<SqpResult> = mesh_points(&[0.0; 6], &[1.0; 6], 2)
        .iter()
        .map(|x0| minimise(&p, x0, &settings()))
        .collect();
    let conv = summary("degenerate", &results);
    let mut counts = [0usize; 3];
    for r in &results {
        match r.stop {
            StopReason::Converged => counts[0] += 1,
            StopReason::StepTooSmall => counts[1] += 1,
            StopReason::Stalled => counts[2] += 1,
            ref other => panic!("unexpected stop {other:?}"),
        }
    }
    let worst = results
        .iter()
        .filter(|r| !r.converged())
        .map(|r| r.kkt_residual)
        .fold(0.0, f64::max);
    eprintln!("degenerate: converged/step-too-small/stalled = {counts:?}, worst KKT {worst:.1e}");
    assert!(conv * 2 >= results.len(), "{conv}/{}", results.len());
    assert!(results
        .iter()
        .all(|r| r.converged() || r.kkt_residual < 1e-5));
}
