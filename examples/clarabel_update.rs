//! Issue 16's first lever, measured: set a QP up once and update its data
//! (Clarabel's `update_P`, `update_q`, `update_A`, `update_b`) against a
//! new solver for every QP, as `optimise::qp` does.
//!
//! ```text
//! cargo run --release --example clarabel_update [COUNT]
//! ```
//!
//! The QPs have the shape of the flight problem's plain SQP subproblem
//! (`src/optimise/qp.rs`): seven variables, a dense positive definite
//! Hessian approximation, two linearised equalities in a zero cone and a
//! box of 14 rows in a nonnegative cone, with the optimiser's tolerances
//! (1e-11). Each of `COUNT` (default 20 000) deterministic QPs is solved
//! both ways, batches alternating so that other load slows both alike.
//! Prints the microseconds per QP each way, their ratio, and how many of
//! the updated solver's solutions are bit for bit a new solver's: the
//! updates scale the new data with the first QP's equilibration
//! (clarabel 0.11 `data_updating.rs`), so the iterates round differently.
//! docs/performance-evidence.md, "Clarabel's data updating", has the
//! figures and what they mean for the search.

use std::time::Instant;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SupportedConeT,
};

/// Variables of the flight problem (Table 2).
const N: usize = 7;
/// Linearised equalities (the force balance).
const EQUALITIES: usize = 2;

/// One QP's data: P (upper triangle), q, A, b.
struct Qp {
    p: CscMatrix<f64>,
    q: Vec<f64>,
    a: CscMatrix<f64>,
    b: Vec<f64>,
}

/// A deterministic number in [0, 1) for QP `k`, entry `i`.
fn unit(k: usize, i: usize) -> f64 {
    ((i * 7919 + k * 104_729) % 1000) as f64 / 1000.0
}

/// QP number `k`: B = diagonal 2–3 plus ±0.05 off the diagonal, the
/// equality rows of a dense Jacobian, the box |d_i| ≤ 0.3–1.3.
fn qp(k: usize) -> Qp {
    let entry = |i: usize, j: usize| {
        let (i, j) = (i.min(j), i.max(j));
        if i == j {
            2.0 + unit(k, i)
        } else {
            0.1 * (unit(k, i * N + j) - 0.5)
        }
    };
    let (mut colptr, mut rows, mut values) = (vec![0], vec![], vec![]);
    for j in 0..N {
        for i in 0..=j {
            rows.push(i);
            values.push(entry(i, j));
        }
        colptr.push(rows.len());
    }
    let p = CscMatrix::new(N, N, colptr, rows, values);
    let q = (0..N).map(|i| unit(k, i + 50) - 0.5).collect();
    let m = EQUALITIES + 2 * N;
    let (mut colptr, mut rows, mut values) = (vec![0], vec![], vec![]);
    for j in 0..N {
        for r in 0..EQUALITIES {
            rows.push(r);
            values.push(unit(k, 31 * r + j + 100) - 0.3);
        }
        rows.extend([EQUALITIES + j, EQUALITIES + N + j]);
        values.extend([1.0, -1.0]);
        colptr.push(rows.len());
    }
    let a = CscMatrix::new(m, N, colptr, rows, values);
    let mut b = vec![0.0; m];
    for (r, value) in b.iter_mut().enumerate().take(EQUALITIES) {
        *value = unit(k, 200 + r) - 0.5;
    }
    for j in 0..N {
        b[EQUALITIES + j] = 0.3 + unit(k, 300 + j);
        b[EQUALITIES + N + j] = 0.3 + unit(k, 400 + j);
    }
    Qp { p, q, a, b }
}

/// The optimiser's settings, with presolve and zero dropping off so that
/// data updates are allowed.
fn settings() -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(200)
        .tol_gap_abs(1e-11)
        .tol_gap_rel(1e-11)
        .tol_feas(1e-11)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .build()
        .expect("valid settings")
}

fn cones() -> [SupportedConeT<f64>; 2] {
    [
        SupportedConeT::ZeroConeT(EQUALITIES),
        SupportedConeT::NonnegativeConeT(2 * N),
    ]
}

/// Solves QPs `range` with a new solver each; returns their solutions.
fn fresh(range: std::ops::Range<usize>) -> Vec<Vec<f64>> {
    range
        .map(|k| {
            let d = qp(k);
            let mut solver =
                DefaultSolver::new(&d.p, &d.q, &d.a, &d.b, &cones(), settings()).expect("set up");
            solver.solve();
            solver.solution.x.clone()
        })
        .collect()
}

/// Solves QPs `range` by updating `solver`'s data; returns their solutions.
fn updated(solver: &mut DefaultSolver<f64>, range: std::ops::Range<usize>) -> Vec<Vec<f64>> {
    range
        .map(|k| {
            let d = qp(k);
            solver.update_P(&d.p.nzval).expect("same pattern");
            solver.update_q(&d.q).expect("same length");
            solver.update_A(&d.a.nzval).expect("same pattern");
            solver.update_b(&d.b).expect("same length");
            solver.solve();
            solver.solution.x.clone()
        })
        .collect()
}

fn main() {
    let count: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("COUNT: a whole number"))
        .unwrap_or(20_000);
    let first = qp(0);
    let mut solver =
        DefaultSolver::new(&first.p, &first.q, &first.a, &first.b, &cones(), settings())
            .expect("set up");
    let batch = 1000;
    let (mut fresh_s, mut updated_s) = (0.0, 0.0);
    let (mut identical, mut largest) = (0, 0.0_f64);
    for start in (0..count).step_by(batch) {
        let range = start..(start + batch).min(count);
        let t = Instant::now();
        let a = fresh(range.clone());
        fresh_s += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let b = updated(&mut solver, range);
        updated_s += t.elapsed().as_secs_f64();
        for (x, y) in a.iter().zip(&b) {
            let d = x
                .iter()
                .zip(y)
                .map(|(u, v)| (u - v).abs())
                .fold(0.0, f64::max);
            identical += usize::from(d == 0.0);
            largest = largest.max(d);
        }
    }
    let per = |s: f64| s / count as f64 * 1e6;
    println!(
        "new solver {:.1} µs per QP, updated {:.1} µs per QP: {:.2}×; \
         {identical} of {count} solutions bit for bit the same, largest |Δd| {largest:.2e}",
        per(fresh_s),
        per(updated_s),
        fresh_s / updated_s
    );
}
