//! The Newton start of the momentum iteration (`MomentumMethod::Newton`)
//! against the previous iteration (`MomentumMethod::Broyden`): the same
//! fixed point within the tolerance, and that fixed point satisfies the
//! momentum balance of eqs 56 and 60, `2ρ A_d |V1 + v| v = F̄1`, on random
//! points of the optimiser's bounds (thesis Table 2). And the start from a
//! nearby point's end (`WingModel::evaluate_from`, the finite-difference
//! gradients' perturbed points) against the start from the balance guess:
//! the same fixed point, in fewer passes.

use wingbeat::model::momentum::{disk_area_m2, MomentumMethod};
use wingbeat::model::*;

/// Deterministic uniform numbers in [0, 1).
struct Uniform(u64);

impl Uniform {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn random_point(u: &mut Uniform) -> (Kinematics, FlightCondition) {
    (
        Kinematics {
            frequency_hz: 50.0 * u.next(),
            elevation_deg: 75.0 * u.next(),
            pronation_deg: 90.0 * u.next(),
            stroke_plane_deg: -90.0 * u.next(),
            extension: u.next(),
            downstroke_ratio: 0.3 + 0.4 * u.next(),
        },
        FlightCondition::level(25.0 * u.next()),
    )
}

/// `|2ρ A_d |V1 + v| v − F̄1|` (N), with `F̄1 = R_γ F̄0` on both wings.
fn momentum_imbalance(bird: &Bird, k: &Kinematics, c: &FlightCondition, e: &Evaluation) -> f64 {
    let (sg, cg) = k.stroke_plane_deg.to_radians().sin_cos();
    let f1 = [cg * e.fx_n - sg * e.fz_n, sg * e.fx_n + cg * e.fz_n];
    let v1 = [c.speed_ms * cg, c.speed_ms * sg];
    let v = e.induced_velocity_ms;
    let u = (v1[0] + v[0]).hypot(v1[1] + v[1]);
    let area = disk_area_m2(k.elevation_deg.to_radians(), bird.wing_length_m);
    let k2 = 2.0 * bird.air_density_kg_m3 * area * u;
    (k2 * v[0] - f1[0]).hypot(k2 * v[1] - f1[1])
}

#[test]
fn newton_start_finds_the_same_fixed_point() {
    let bird = Bird::pigeon();
    let mut u = Uniform(0x2545_f491_4f6c_dd1d);
    for resolution in [
        Resolution {
            elements: 8,
            timesteps: 64,
        },
        Resolution::default(),
    ] {
        let broyden = WingModel::new(&bird, resolution).unwrap();
        let newton = broyden.clone().with_momentum(MomentumMethod::Newton);
        let tolerance = 1e-12;
        let options = EvalOptions {
            momentum_tolerance_ms: tolerance,
            ..EvalOptions::default()
        };
        let (mut both, mut passes) = (0, [0, 0]);
        for i in 0..120 {
            let (k, c) = if i == 0 {
                (Kinematics::TABLE_4, FlightCondition::level(12.1))
            } else {
                random_point(&mut u)
            };
            let a = newton.evaluate(&k, &c, &options).unwrap();
            let b = broyden.evaluate(&k, &c, &options).unwrap();
            if !(a.converged && b.converged) {
                // Near the fold of momentum theory neither may converge;
                // where one does, the other must too.
                assert_eq!(a.converged, b.converged, "{k:?} {c:?}");
                continue;
            }
            both += 1;
            passes[0] += a.momentum_passes;
            passes[1] += b.momentum_passes;
            // |G(v) − v| < tol for both; the fixed points agree to a few
            // tolerances (|v − v*| ≈ |J⁻¹| |r|).
            let dv = (a.induced_velocity_ms[0] - b.induced_velocity_ms[0])
                .hypot(a.induced_velocity_ms[1] - b.induced_velocity_ms[1]);
            assert!(dv < 1e-10, "{k:?} {c:?}: |Δv| = {dv:e}");
            assert!((a.power_w - b.power_w).abs() <= 1e-9 * b.power_w.abs().max(1.0));
            // The balance of eqs 56 and 60 at the Newton start's v, to the
            // tolerance times the slope 2ρA_d|U| of its left side (plus rounding).
            let imbalance = momentum_imbalance(&bird, &k, &c, &a);
            let force = a.fx_n.hypot(a.fz_n);
            assert!(
                imbalance < 1e-9 * force.max(1.0),
                "{k:?} {c:?}: {imbalance:e} N"
            );
        }
        assert!(both >= 100, "{both} points converged");
        assert!(passes[0] < passes[1], "passes {passes:?}");
    }
}

/// A point drawn uniformly from the optimiser's default bounds (thesis
/// Table 2; speed 0–25 m/s), `T_d = 0.5`, in [`Variable::ALL`] order.
fn point_in_bounds(u: &mut Uniform) -> [f64; 7] {
    Variable::ALL.map(|v| match v {
        Variable::DownstrokeRatio => 0.5,
        _ => {
            let (lo, hi) = v.default_bounds();
            lo + (hi - lo) * u.next()
        }
    })
}

/// The model's inputs at the physical values `x` ([`Variable::ALL`] order).
fn inputs(x: &[f64; 7]) -> (Kinematics, FlightCondition) {
    let at = |v: Variable| x[v.index()];
    let kinematics = Kinematics {
        frequency_hz: at(Variable::FrequencyHz),
        elevation_deg: at(Variable::ElevationDeg),
        pronation_deg: at(Variable::PronationDeg),
        stroke_plane_deg: at(Variable::StrokePlaneDeg),
        extension: at(Variable::Extension),
        downstroke_ratio: at(Variable::DownstrokeRatio),
    };
    (kinematics, FlightCondition::level(at(Variable::SpeedMs)))
}

/// The perturbed points of the search's forward differences
/// (`x + h e_i`, h = 1e-6 of each variable's range) evaluated with the
/// momentum iteration started from where their base point's ended
/// (`WingModel::evaluate_from`, `search.fd_warm_start=true`)
/// reach the same fixed point as started from the balance guess (the
/// previous method) — |Δv| < 1e-10 m/s, the power within 1e-9 relative —
/// at Table 4 and at random points of the bounds, in fewer passes.
#[test]
fn a_start_from_the_base_point_finds_the_same_fixed_point_in_fewer_passes() {
    let bird = Bird::pigeon();
    let resolution = Resolution {
        elements: 8,
        timesteps: 64,
    };
    let model = WingModel::new(&bird, resolution).unwrap();
    let options = EvalOptions {
        momentum_tolerance_ms: 1e-12,
        ..EvalOptions::default()
    };
    let table_4 = {
        let mut x = [0.0; 7];
        let k = Kinematics::TABLE_4;
        for (v, value) in [
            (Variable::SpeedMs, 12.1),
            (Variable::FrequencyHz, k.frequency_hz),
            (Variable::ElevationDeg, k.elevation_deg),
            (Variable::PronationDeg, k.pronation_deg),
            (Variable::StrokePlaneDeg, k.stroke_plane_deg),
            (Variable::Extension, k.extension),
            (Variable::DownstrokeRatio, k.downstroke_ratio),
        ] {
            x[v.index()] = value;
        }
        x
    };
    let mut u = Uniform(0x9e37_79b9_7f4a_7c15);
    let (mut perturbed, mut passes) = (0usize, [0usize; 3]); // base, cold, warm
    let mut table_4_passes = [0usize; 3];
    for i in 0..60 {
        let x = if i == 0 {
            table_4
        } else {
            point_in_bounds(&mut u)
        };
        let (k, c) = inputs(&x);
        let (base, end) = model.evaluate_from(&k, &c, &options, None).unwrap();
        if !base.converged {
            continue;
        }
        for v in Variable::ALL {
            let (lo, hi) = v.default_bounds();
            let mut xp = x;
            let h = 1e-6 * (hi - lo);
            xp[v.index()] += if x[v.index()] + h <= hi { h } else { -h };
            let (kp, cp) = inputs(&xp);
            let cold = model.evaluate(&kp, &cp, &options).unwrap();
            let (warm, _) = model.evaluate_from(&kp, &cp, &options, Some(&end)).unwrap();
            assert!(cold.converged && warm.converged, "{xp:?}");
            let dv = (warm.induced_velocity_ms[0] - cold.induced_velocity_ms[0])
                .hypot(warm.induced_velocity_ms[1] - cold.induced_velocity_ms[1]);
            assert!(dv < 1e-10, "{xp:?}: |Δv| = {dv:e}");
            let dp = (warm.power_w - cold.power_w).abs();
            assert!(
                dp <= 1e-9 * cold.power_w.abs().max(1.0),
                "{xp:?}: ΔP = {dp:e}"
            );
            let counts = [
                base.momentum_passes,
                cold.momentum_passes,
                warm.momentum_passes,
            ];
            for (total, n) in passes.iter_mut().zip(counts) {
                *total += n;
            }
            if i == 0 {
                for (total, n) in table_4_passes.iter_mut().zip(counts) {
                    *total += n;
                }
            }
            perturbed += 1;
        }
    }
    let mean = |p: [usize; 3], n: usize| p.map(|p| p as f64 / n as f64);
    let all = mean(passes, perturbed);
    let t4 = mean(table_4_passes, Variable::ALL.len());
    eprintln!(
        "passes per evaluation (base, perturbed from the balance guess, perturbed from the base): \
         Table 4 {t4:?}; {perturbed} perturbed points {all:?}"
    );
    assert!(perturbed >= 40 * Variable::ALL.len(), "{perturbed}");
    assert!(all[2] < 0.6 * all[1], "{all:?}");
}
