//! Step 1 of the exact gradient ([`super`]): the beat sampled again in dual
//! numbers, per time point ([`Pose`]): the joint angles (eqs 69–71 with the
//! `T_d` transform), the rotations (eqs 11–13 and 45), the paths and their
//! central differences (eqs 37–45).

use super::{three, Pose, D};
use crate::model::evaluate::WingModel;
use crate::model::kinematics::{transformed_phase, FlightCondition, Kinematics};

/// One time point's paths per unit lever, arm and hand, and the rotation
/// `C = (R_θ R_φ) R_γ`, for the central differences.
type Path = ([D; 3], [D; 3], [[D; 3]; 3]);

impl WingModel {
    /// Step 1 in dual numbers (module doc), mirroring `Beat::sample` and
    /// `velocity_fields`.
    pub(super) fn poses(&self, kin: &Kinematics, cond: &FlightCondition) -> Vec<Pose> {
        let (paths, mut poses) = self.dual_beat(kin);
        self.dual_velocities(kin, cond, &paths, &mut poses);
        poses
    }

    /// Joint angles, rotations and paths per unit lever per time point; the
    /// poses' velocities are left zero for [`dual_velocities`](Self::dual_velocities).
    fn dual_beat(&self, kin: &Kinematics) -> (Vec<Path>, Vec<Pose>) {
        let n_t = self.resolution.timesteps;
        let var = |value: f64, k: usize| D::variable(value, k);
        let (amp_phi, amp_theta) = (var(kin.elevation_deg, 1), var(kin.pronation_deg, 2));
        let (gamma, ext, td) = (
            var(kin.stroke_plane_deg, 3),
            var(kin.extension, 4),
            var(kin.downstroke_ratio, 5),
        );
        let rad = std::f64::consts::PI / 180.0;
        let flapping = kin.frequency_hz > 0.0;
        let sigma_max = self.bird.max_circumduction_deg.to_radians();
        let (sg, cg) = (gamma * rad).sin_cos();
        // Joint angles, rotations and paths per unit lever, P and H.
        let mut paths = Vec::with_capacity(n_t);
        let mut poses = Vec::with_capacity(n_t);
        for n in 0..n_t {
            let p = n as f64 / n_t as f64;
            let tau = if flapping {
                dual_phase(p, kin.downstroke_ratio, td)
            } else {
                D::constant(0.0)
            };
            let (s, c) = tau.sin_cos();
            let e = (D::constant(1.0) - ext) * s * 0.5 + (ext + 1.0) * 0.5; // eq 71
            let phi = amp_phi * rad * c; // eq 69
            let theta = amp_theta * rad * s; // eq 70
            let sigma = (D::constant(1.0) - e) * -sigma_max;
            let ((sp, cp), (st, ct), (ss, cs)) = (phi.sin_cos(), theta.sin_cos(), sigma.sin_cos());
            let zero = D::constant(0.0);
            let one = D::constant(1.0);
            let arm = [
                [ct, st * sp, -(st * cp)],
                [zero, cp, sp],
                [st, -(ct * sp), ct * cp],
            ];
            let pronation = [[ct, zero, -st], [zero, one, zero], [st, zero, ct]];
            // C = (R_θ R_φ) R_γ: columns 0 and 2 rotate about y.
            let c_wing: [[D; 3]; 3] = three(|i| {
                [
                    arm[i][0] * cg + arm[i][2] * sg,
                    arm[i][1],
                    arm[i][2] * cg - arm[i][0] * sg,
                ]
            });
            let arm_path: [D; 3] = three(|a| e * c_wing[1][a]);
            let hand_path: [D; 3] = three(|a| e * cs * c_wing[1][a] + e * ss * c_wing[2][a]);
            paths.push((arm_path, hand_path, c_wing));
            poses.push(Pose {
                e,
                cos_sigma: cs,
                sin_sigma: ss,
                cos_theta: ct,
                phi,
                to_blade: [arm, circumducted(arm, cs, ss)],
                elevation_to_blade: [pronation, circumducted(pronation, cs, ss)],
                offset: [[zero; 3]; 2],
                per_lever: [[zero; 3]; 2],
            });
        }
        (paths, poses)
    }

    /// Eq 39 with `1/(2Δt) = f N / 2` and eqs 42–45: the group velocities
    /// at zero lever without `v_i`, and per unit lever, into `poses`.
    fn dual_velocities(
        &self,
        kin: &Kinematics,
        cond: &FlightCondition,
        paths: &[Path],
        poses: &mut [Pose],
    ) {
        let n_t = self.resolution.timesteps;
        let (f, speed) = (
            D::variable(kin.frequency_hz, 0),
            D::variable(cond.speed_ms, 6),
        );
        let flapping = kin.frequency_hz > 0.0;
        let wrist = self.elements.wrist_m;
        // Eq 39 with 1/(2Δt) = f N / 2 (zero for the held wing), eqs 42–45.
        let half_rate = if flapping {
            f * (0.5 * n_t as f64)
        } else {
            D::constant(0.0)
        };
        for n in 0..n_t {
            let (prev, next) = (&paths[(n + n_t - 1) % n_t], &paths[(n + 1) % n_t]);
            let c = &paths[n].2;
            let rate = |a: [D; 3], b: [D; 3]| -> [D; 3] { three(|k| (b[k] - a[k]) * half_rate) };
            let (arm_rate, hand_rate) = (rate(prev.0, next.0), rate(prev.1, next.1));
            let to_wing = |v: [D; 3]| -> [D; 3] {
                three(|i| c[i][0] * v[0] + c[i][1] * v[1] + c[i][2] * v[2])
            };
            let arm_per_lever = to_wing(arm_rate);
            let hand_rate3 = to_wing(hand_rate);
            let arm_offset: [D; 3] = three(|i| c[i][0] * speed);
            let wrist_velocity: [D; 3] = three(|i| arm_offset[i] + arm_per_lever[i] * wrist);
            let pose = &mut poses[n];
            let (cs, ss) = (pose.cos_sigma, pose.sin_sigma);
            let rotate = |u: [D; 3]| [u[0], cs * u[1] + ss * u[2], cs * u[2] - ss * u[1]];
            pose.offset = [arm_offset, rotate(wrist_velocity)];
            pose.per_lever = [arm_per_lever, rotate(hand_rate3)];
        }
    }
}

/// The phase `τ = 2π p′` of `transformed_phase` at `p`, with its `T_d`
/// derivative (`td`, the downstroke ratio as a dual number).
fn dual_phase(p: f64, downstroke_ratio: f64, td: D) -> D {
    // p′ of `transformed_phase`, with its T_d derivative.
    let value = std::f64::consts::TAU * transformed_phase(p, downstroke_ratio);
    let phase = if p < downstroke_ratio {
        D::constant(p) / (td * 2.0)
    } else {
        (D::constant(p) - td) / ((D::constant(1.0) - td) * 2.0) + 0.5
    };
    D {
        value,
        ..phase * std::f64::consts::TAU
    }
}

/// `R_σ m`: the rows 1 and 2 of `m` turned by the circumduction `σ`
/// (`cs`, `ss`: `cos σ`, `sin σ`).
fn circumducted(m: [[D; 3]; 3], cs: D, ss: D) -> [[D; 3]; 3] {
    let row = |k: usize| {
        [
            m[0][k],
            cs * m[1][k] + ss * m[2][k],
            cs * m[2][k] - ss * m[1][k],
        ]
    };
    let cols = [row(0), row(1), row(2)];
    three(|i| three(|k| cols[k][i]))
}
