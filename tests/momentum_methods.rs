//! The Newton start of the momentum iteration (`MomentumMethod::Newton`)
//! against the previous iteration (`MomentumMethod::Broyden`): the same
//! fixed point within the tolerance, and that fixed point satisfies the
//! momentum balance of eqs 56 and 60, `2ρ A_d |V1 + v| v = F̄1`, on random
//! points of the optimiser's bounds (thesis Table 2).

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
