//! Modified momentum theory (thesis §4.2.7, eqs 51–60; docs/model.md#momentum-theory).
//!
//! The wings are an actuator disk of area `A_d = 2 max(Φ, 1°) l*²` in the
//! stroke plane. For the mean force on both wings in stroke-plane axes
//! `F̄1 = (F̄x1, F̄z1)` the induced velocity is
//!
//! ```text
//! v_i = F̄1 / (2 ρ A_d U),     U = |V1 + v_i|,     V1 = R_γ V∞ x̂0     (eqs 56, 60)
//! ```
//!
//! so `v_i` is parallel to `F̄1`: `v_i = k F̂` with `k ≥ 0` a root of
//!
//! ```text
//! k² (k² + 2 b k + |V1|²) = c²,     b = V1·F̂,     c = |F̄1| / (2 ρ A_d).
//! ```
//!
//! We take the smallest non-negative root. The outer blade-element ↔ momentum
//! loop (Fig 17) is a fixed point `v = G(v)`, solved here by Broyden's method
//! with a fixed-point fallback, or started from the exact Jacobian of the
//! first pass ([`MomentumMethod::Newton`], not the default), or from where
//! the iteration of a nearby point ended ([`solve_near`]: the perturbed
//! points of the optimiser's finite-difference gradients).

/// How the blade-element ↔ momentum iteration solves `v = G(v)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MomentumMethod {
    /// Broyden's method from the Jacobian `−I` ([`solve_fixed_point`]): the
    /// iteration before issue 16, and still the default.
    #[default]
    Broyden,
    /// The first pass also sums `∂F̄1/∂v` (`model/induced_jacobian.rs`), so
    /// the first step is Newton's on `r(v) = G(v) − v`; Broyden's updates
    /// carry the Jacobian on ([`solve_from`]). One pass fewer at Table 4
    /// (4 against 5), but summing `∂F̄1/∂v` costs about one and a half
    /// passes, so an evaluation is not yet cheaper (docs/performance-evidence.md,
    /// "The momentum iteration"):
    /// not the default.
    Newton,
}

/// Disk area `A_d = 2 max(Φ, 1°) l*²` of both wings (m²).
pub fn disk_area_m2(elevation_amplitude_rad: f64, wing_length_m: f64) -> f64 {
    2.0 * elevation_amplitude_rad.max(1f64.to_radians()) * wing_length_m * wing_length_m
}

/// Induced velocity `(v_x1, v_z1)` that momentum theory gives for the mean
/// force `force_n = (F̄x1, F̄z1)` on both wings and the freestream
/// `freestream_ms = (V_x1, V_z1)` in stroke-plane axes.
pub fn induced_velocity(
    force_n: [f64; 2],
    freestream_ms: [f64; 2],
    air_density: f64,
    disk_area: f64,
) -> [f64; 2] {
    let f = force_n[0].hypot(force_n[1]);
    if f == 0.0 || !f.is_finite() {
        return [0.0, 0.0];
    }
    let dir = [force_n[0] / f, force_n[1] / f];
    let c = f / (2.0 * air_density * disk_area);
    let b = freestream_ms[0] * dir[0] + freestream_ms[1] * dir[1];
    let v2 = freestream_ms[0].powi(2) + freestream_ms[1].powi(2);
    let k = smallest_root(b, v2, c);
    [k * dir[0], k * dir[1]]
}

/// Smallest `k ≥ 0` with `g(k) = k²(k² + 2bk + v2) − c² = 0`, `c > 0`.
///
/// `g(0) = −c² < 0`, and since `k |V1 + kF̂| ≥ k (k − |V1|)`, `g` is
/// non-negative at `k_max = |V1|/2 + √(|V1|²/4 + c)`. The first sign change on
/// a grid over `[0, k_max]` brackets the smallest root, refined to machine
/// precision (adjacent floats `lo < hi` with `g(lo) < 0 ≤ g(hi)`, answer their
/// midpoint) by Newton's method safeguarded by bisection: a Newton step that
/// would leave the bracket is replaced by bisection, and once Newton stops
/// moving the float next to it on the other side is probed. About ten
/// evaluations of `g` instead of bisection's sixty; any bracket still open
/// after that is finished by bisection.
fn smallest_root(b: f64, v2: f64, c: f64) -> f64 {
    let g = |k: f64| k * k * (k * k + 2.0 * b * k + v2) - c * c;
    let slope = |k: f64| k * (4.0 * k * k + 6.0 * b * k + 2.0 * v2);
    let (mut lo, mut hi) = root_bracket(b, v2, c);
    let adjacent = |lo: f64, hi: f64| {
        let mid = 0.5 * (lo + hi);
        mid <= lo || mid >= hi
    };
    let mut k = 0.5 * (lo + hi);
    for _ in 0..60 {
        let gk = g(k);
        if gk >= 0.0 {
            hi = k;
        } else {
            lo = k;
        }
        if adjacent(lo, hi) {
            break;
        }
        let newton = k - gk / slope(k);
        k = if newton == k {
            // Converged to rounding: the neighbouring float towards the
            // other end of the bracket (k > lo ≥ 0, so k is positive).
            f64::from_bits(if gk >= 0.0 {
                k.to_bits() - 1
            } else {
                k.to_bits() + 1
            })
        } else if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    bisect(g, lo, hi)
}

/// The first cell `[lo, hi]` of a 32-point grid over `[0, k_max]` where `g`
/// changes sign (see [`smallest_root`]).
fn root_bracket(b: f64, v2: f64, c: f64) -> (f64, f64) {
    let g = |k: f64| k * k * (k * k + 2.0 * b * k + v2) - c * c;
    let v = v2.sqrt();
    let k_max = 0.5 * v + (0.25 * v2 + c).sqrt();
    const GRID: usize = 32;
    let mut lo = 0.0;
    for i in 1..=GRID {
        let k = k_max * i as f64 / GRID as f64;
        if g(k) >= 0.0 {
            return (lo, k);
        }
        lo = k;
    }
    (lo, k_max)
}

/// Bisection of `[lo, hi]` (`g(lo) < 0 ≤ g(hi)`) down to adjacent floats;
/// returns their midpoint.
fn bisect(g: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Outcome of the blade-element ↔ momentum iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convergence {
    /// True when `|G(v) − v| < tolerance`.
    pub converged: bool,
    /// Number of blade-element passes used.
    pub passes: usize,
    /// Final `|G(v) − v|` (m/s).
    pub residual_ms: f64,
}

/// Solve `v = G(v)` in two dimensions.
///
/// `pass(v)` runs the blade-element model at induced velocity `v` and returns
/// `G(v)`, the momentum-theory induced velocity for the resulting mean force.
/// Broyden's ("good") method on `r(v) = G(v) − v`, starting from `v0` with the
/// Jacobian `−I` (so the first step is a plain fixed-point step); a step that
/// does not reduce `|r|` is halved, and after three halvings the Jacobian is
/// reset. Returns where the iteration ended: the last point evaluated by
/// `pass`, which is the converged one on success, so the caller's scratch
/// state belongs to it, and Broyden's Jacobian there.
pub fn solve_fixed_point(
    v0: [f64; 2],
    tolerance: f64,
    max_passes: usize,
    mut pass: impl FnMut([f64; 2]) -> [f64; 2],
) -> (MomentumStart, Convergence) {
    let g0 = pass(v0);
    let first = FirstPass {
        v: v0,
        g: g0,
        jacobian: None,
    };
    solve_from(first, tolerance, max_passes, pass)
}

/// Where an iteration ended, to start another one near it
/// ([`solve_near`]): the induced velocity and Broyden's estimate of the
/// Jacobian of `r(v) = G(v) − v` there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MomentumStart {
    /// The last induced velocity of the iteration (m/s): the converged one
    /// when it converged.
    pub v: [f64; 2],
    /// Broyden's estimate of `∂r/∂v` at `v` (row-major).
    pub jacobian: [f64; 4],
}

impl MomentumStart {
    /// The state of an iteration that made no step: `v`, Jacobian `−I`.
    pub fn at(v: [f64; 2]) -> MomentumStart {
        MomentumStart {
            v,
            jacobian: START_JACOBIAN,
        }
    }
}

/// The first blade-element pass of the iteration, made by the caller: at
/// `v`, `G(v)`, and `∂G/∂v` if the pass computed it
/// ([`momentum_map_jacobian`]).
#[derive(Debug, Clone, Copy)]
pub struct FirstPass {
    /// Where the pass was made.
    pub v: [f64; 2],
    /// `G(v)`.
    pub g: [f64; 2],
    /// `∂G/∂v` at `v` (row-major), if known.
    pub jacobian: Option<[f64; 4]>,
}

/// [`solve_fixed_point`] after its first pass. With `first.jacobian` the
/// iteration starts from the Jacobian `∂G/∂v − I` of `r` instead of `−I`:
/// its first step is Newton's, and Broyden's updates carry it on; without,
/// it is [`solve_fixed_point`]. Counts `first` as one pass.
pub fn solve_from(
    first: FirstPass,
    tolerance: f64,
    max_passes: usize,
    pass: impl FnMut([f64; 2]) -> [f64; 2],
) -> (MomentumStart, Convergence) {
    let jacobian = match first.jacobian {
        Some(j) if j.iter().all(|x| x.is_finite()) => [j[0] - 1.0, j[1], j[2], j[3] - 1.0],
        _ => START_JACOBIAN,
    };
    iterate(first.v, first.g, jacobian, tolerance, max_passes, pass)
}

/// The iteration from where another one ended, at a nearby problem (the
/// perturbed points of a finite-difference gradient,
/// docs/performance-evidence.md, "Finite-difference neighbours"):
/// the first pass at `start.v`, then Broyden's method from
/// `start.jacobian` (from `−I` if that is not finite). Near the fixed point
/// it was taken at, the first step is nearly Newton's, so the iteration
/// converges in two or three passes instead of six to nine, to the same
/// fixed point within `tolerance`.
pub fn solve_near(
    start: &MomentumStart,
    tolerance: f64,
    max_passes: usize,
    mut pass: impl FnMut([f64; 2]) -> [f64; 2],
) -> (MomentumStart, Convergence) {
    let g = pass(start.v);
    let jacobian = if start.jacobian.iter().all(|x| x.is_finite()) {
        start.jacobian
    } else {
        START_JACOBIAN
    };
    iterate(start.v, g, jacobian, tolerance, max_passes, pass)
}

/// Broyden's method on `r(v) = G(v) − v` from `v` (with `g = G(v)`, one
/// pass) and the Jacobian estimate `jac` of `r`.
fn iterate(
    v: [f64; 2],
    g: [f64; 2],
    jac: [f64; 4],
    tolerance: f64,
    max_passes: usize,
    mut pass: impl FnMut([f64; 2]) -> [f64; 2],
) -> (MomentumStart, Convergence) {
    let mut it = Broyden {
        pass: &mut pass,
        passes: 1,
        max_passes,
        jac,
    };
    let mut v = v;
    let mut r = [g[0] - v[0], g[1] - v[1]];
    while norm(r) >= tolerance && it.passes < max_passes {
        let d = it.newton_step(r);
        match it.halving_search(v, r, d) {
            Some((trial, rt, step)) => {
                it.update(step, [rt[0] - r[0], rt[1] - r[1]]);
                v = trial;
                r = rt;
            }
            None => {
                let stop;
                (v, r, stop) = it.restart(v, r);
                if stop {
                    break;
                }
            }
        }
    }
    let residual_ms = norm(r);
    (
        MomentumStart {
            v,
            jacobian: it.jac,
        },
        Convergence {
            converged: residual_ms < tolerance,
            passes: it.passes,
            residual_ms,
        },
    )
}

/// `∂G/∂v` from `∂F̄1/∂v`: `G(v)` is the `w` with `M(w) = 2ρ A_d |V1 + w| w
/// = F̄1(v)` (eqs 56, 60; `F̄1` on both wings), so by the implicit-function
/// theorem `∂G/∂v = (∂M/∂w)⁻¹ ∂F̄1/∂v` with
/// `∂M/∂w = 2ρ A_d (|U| I + w Uᵀ/|U|)`, `U = V1 + w`, at `w = G(v)`.
/// `None` where `∂M/∂w` is singular (no force: `U = V1 + 0` may vanish; the
/// fold where two roots of the quartic meet).
pub fn momentum_map_jacobian(
    induced: [f64; 2],
    force_jacobian: [f64; 4],
    freestream_ms: [f64; 2],
    air_density: f64,
    disk_area: f64,
) -> Option<[f64; 4]> {
    let u = [freestream_ms[0] + induced[0], freestream_ms[1] + induced[1]];
    let speed = norm(u);
    let k = 2.0 * air_density * disk_area;
    if speed.is_nan() || speed <= 0.0 {
        return None;
    }
    let p = [
        k * (speed + induced[0] * u[0] / speed),
        k * induced[0] * u[1] / speed,
        k * induced[1] * u[0] / speed,
        k * (speed + induced[1] * u[1] / speed),
    ];
    let det = p[0] * p[3] - p[1] * p[2];
    let singular = det.abs() <= 1e-12 * (p[0] * p[0] + p[3] * p[3]);
    if singular || !det.is_finite() {
        return None;
    }
    let inverse = [p[3] / det, -p[1] / det, -p[2] / det, p[0] / det];
    let j = force_jacobian;
    Some([
        inverse[0] * j[0] + inverse[1] * j[2],
        inverse[0] * j[1] + inverse[1] * j[3],
        inverse[2] * j[0] + inverse[3] * j[2],
        inverse[2] * j[1] + inverse[3] * j[3],
    ])
}

/// The Jacobian estimate the iteration starts (and restarts) from: `−I`, so
/// the first step is a plain fixed-point step.
const START_JACOBIAN: [f64; 4] = [-1.0, 0.0, 0.0, -1.0];

fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

/// The state of [`solve_fixed_point`]: the blade-element pass, the passes
/// used and Broyden's Jacobian estimate of `r(v) = G(v) − v` (row-major 2×2).
struct Broyden<'p, F: FnMut([f64; 2]) -> [f64; 2]> {
    pass: &'p mut F,
    passes: usize,
    max_passes: usize,
    jac: [f64; 4],
}

impl<F: FnMut([f64; 2]) -> [f64; 2]> Broyden<'_, F> {
    /// `r(v) = G(v) − v`, one pass.
    fn residual(&mut self, v: [f64; 2]) -> [f64; 2] {
        let g = (self.pass)(v);
        self.passes += 1;
        [g[0] - v[0], g[1] - v[1]]
    }

    /// The Newton–Broyden step `d = −J⁻¹ r` (with a singular J: reset to
    /// −I, whose step is `r`).
    fn newton_step(&mut self, r: [f64; 2]) -> [f64; 2] {
        let jac = self.jac;
        let det = jac[0] * jac[3] - jac[1] * jac[2];
        if det.abs() > 1e-12 && det.is_finite() {
            [
                -(jac[3] * r[0] - jac[1] * r[1]) / det,
                -(-jac[2] * r[0] + jac[0] * r[1]) / det,
            ]
        } else {
            self.jac = START_JACOBIAN;
            r
        }
    }

    /// Try `v + d`, halving `d` up to three times, until `|r|` decreases:
    /// the accepted point, its residual and the step taken.
    fn halving_search(
        &mut self,
        v: [f64; 2],
        r: [f64; 2],
        mut d: [f64; 2],
    ) -> Option<([f64; 2], [f64; 2], [f64; 2])> {
        for _ in 0..4 {
            let trial = [v[0] + d[0], v[1] + d[1]];
            let rt = self.residual(trial);
            if rt[0].is_finite() && rt[1].is_finite() && norm(rt) < norm(r) {
                return Some((trial, rt, d));
            }
            if self.passes >= self.max_passes {
                return None;
            }
            d = [0.5 * d[0], 0.5 * d[1]];
        }
        None
    }

    /// Broyden's ("good") update `J += (Δr − J d) dᵀ / (dᵀ d)`.
    fn update(&mut self, step: [f64; 2], dr: [f64; 2]) {
        let jac = &mut self.jac;
        let jd = [
            jac[0] * step[0] + jac[1] * step[1],
            jac[2] * step[0] + jac[3] * step[1],
        ];
        let dd = step[0] * step[0] + step[1] * step[1];
        if dd > 0.0 {
            let u = [(dr[0] - jd[0]) / dd, (dr[1] - jd[1]) / dd];
            jac[0] += u[0] * step[0];
            jac[1] += u[0] * step[1];
            jac[2] += u[1] * step[0];
            jac[3] += u[1] * step[1];
        }
    }

    /// No decrease: restart with J = −I, re-evaluating at `v` (so the
    /// caller's state matches it), then take a damped fixed-point step
    /// `v + ½ r` to escape the stall. Returns the new point and residual,
    /// and whether the passes ran out on the way.
    fn restart(&mut self, v: [f64; 2], r: [f64; 2]) -> ([f64; 2], [f64; 2], bool) {
        self.jac = START_JACOBIAN;
        if self.passes >= self.max_passes {
            return (v, r, true);
        }
        let r = self.residual(v);
        if self.passes >= self.max_passes {
            return (v, r, true);
        }
        let trial = [v[0] + 0.5 * r[0], v[1] + 0.5 * r[1]];
        (trial, self.residual(trial), false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hover_root_is_the_classical_induced_speed() {
        // V = 0: k⁴ = c², k = √c = √(|F| / (2ρA)).
        let (rho, area) = (1.225, 0.3);
        let v = induced_velocity([0.0, 3.9], [0.0, 0.0], rho, area);
        let expected = (3.9 / (2.0 * rho * area)).sqrt();
        assert!(v[0].abs() < 1e-15);
        assert!((v[1] - expected).abs() < 1e-12 * expected);
    }

    #[test]
    fn momentum_equation_is_satisfied() {
        let (rho, area) = (1.225, 0.25);
        for (f, vinf) in [
            ([0.5, 3.9], [11.0, -3.0]),
            ([-0.2, 4.0], [5.0, 2.0]),
            ([1.0, -1.0], [-8.0, 8.0]),
        ] {
            let v = induced_velocity(f, vinf, rho, area);
            let u = (vinf[0] + v[0]).hypot(vinf[1] + v[1]);
            for c in 0..2 {
                let rhs = f[c] / (2.0 * rho * area * u);
                assert!((v[c] - rhs).abs() < 1e-12, "{v:?} vs {rhs}");
            }
        }
    }

    #[test]
    fn smallest_root_is_taken_when_several_exist() {
        // b < 0 makes k|V1 + kF̂| non-monotonic: k(v − k) rises to v²/4 then falls.
        // With c just below v²/4 there are roots on both sides of k = v/2.
        let (b, v2): (f64, f64) = (-10.0, 100.0);
        let c = 24.0;
        let k = smallest_root(b, v2, c);
        assert!(k < 5.0, "k = {k}");
        assert!((k * k * (k * k + 2.0 * b * k + v2) - c * c).abs() < 1e-9);
    }

    #[test]
    fn newton_refinement_finds_the_bisection_root() {
        // Against plain bisection of the same bracket: the same adjacent
        // floats (so the same answer) in all but noise-level cases, where
        // they may differ by an ulp or two.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut same, mut total) = (0, 0);
        for _ in 0..20_000 {
            let v = 30.0 * uniform();
            let b = v * (2.0 * uniform() - 1.0);
            let c = 10f64.powf(4.0 * uniform() - 2.0);
            let g = |k: f64| k * k * (k * k + 2.0 * b * k + v * v) - c * c;
            let (lo, hi) = root_bracket(b, v * v, c);
            let want = bisect(g, lo, hi);
            let got = smallest_root(b, v * v, c);
            total += 1;
            same += usize::from(got == want);
            assert!(
                (got - want).abs() <= 4.0 * f64::EPSILON * want,
                "{b} {v} {c}: {got} vs {want}"
            );
        }
        assert!(same * 100 >= 99 * total, "{same} of {total} identical");
    }

    #[test]
    fn fixed_point_solver_converges_on_a_contraction() {
        let target = [0.3, 1.7];
        let (end, conv) = solve_fixed_point([0.0, 0.0], 1e-12, 50, |v| {
            [
                target[0] + 0.5 * (v[1] - target[1]),
                target[1] - 0.4 * (v[0] - target[0]),
            ]
        });
        assert!(conv.converged);
        let v = end.v;
        assert!((v[0] - target[0]).abs() < 1e-11 && (v[1] - target[1]).abs() < 1e-11);
        assert!(conv.passes < 10, "passes = {}", conv.passes);
    }

    #[test]
    fn a_start_near_the_fixed_point_converges_in_fewer_passes_to_it() {
        // A contraction with a cross-coupling, and the same map shifted by
        // 1e-6 (a finite-difference perturbation of the model's inputs).
        let map = |shift: f64| {
            move |v: [f64; 2]| {
                [
                    0.3 + shift + 0.5 * (v[1] - 1.7) + 0.1 * (v[0] - 0.3).powi(2),
                    1.7 - 0.4 * (v[0] - 0.3) + 0.05 * (v[1] - 1.7).powi(2),
                ]
            }
        };
        let (base, _) = solve_fixed_point([0.0, 0.0], 1e-12, 50, map(0.0));
        let (cold, cold_conv) = solve_fixed_point([0.0, 0.0], 1e-12, 50, map(1e-6));
        let (warm, warm_conv) = solve_near(&base, 1e-12, 50, map(1e-6));
        assert!(cold_conv.converged && warm_conv.converged);
        assert!(
            warm_conv.passes < cold_conv.passes,
            "{warm_conv:?} {cold_conv:?}"
        );
        assert!(warm_conv.passes <= 4, "{warm_conv:?}");
        for c in 0..2 {
            assert!((warm.v[c] - cold.v[c]).abs() < 1e-11, "{warm:?} {cold:?}");
        }
        // Without a usable Jacobian it is the iteration from −I at v.
        let broken = MomentumStart {
            jacobian: [f64::NAN; 4],
            ..base
        };
        let (from_broken, _) = solve_near(&broken, 1e-12, 50, map(1e-6));
        let (plain, _) = solve_fixed_point(base.v, 1e-12, 50, map(1e-6));
        assert_eq!(from_broken, plain);
    }

    #[test]
    fn non_convergence_is_reported() {
        // G(v) = v + 1 has no fixed point.
        let (_, conv) = solve_fixed_point([0.0, 0.0], 1e-9, 20, |v| [v[0] + 1.0, v[1]]);
        assert!(!conv.converged);
        assert!(conv.passes <= 20);
    }
}
