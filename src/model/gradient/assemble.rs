//! Steps 3–4 of the exact gradient ([`super`]): the mean force (eq 49),
//! torque (eq 48) and balance (eqs 5–6) in dual numbers, and the derivative
//! of the momentum fixed point `H(v, x) = 0` (eqs 56, 60) by the
//! implicit-function theorem.

use super::{Gradient, Pose, D, ELEVATION};
use crate::model::evaluate::{EvalOptions, WingModel};
use crate::model::kinematics::{FlightCondition, Kinematics};

impl WingModel {
    /// Steps 3–4: outputs and the implicit-function derivative (module doc).
    pub(super) fn assemble(
        &self,
        kin: &Kinematics,
        cond: &FlightCondition,
        poses: &[Pose],
        sums: &[[[D; 4]; 2]],
        v: [f64; 2],
        options: &EvalOptions,
    ) -> Gradient {
        let bird = &self.bird;
        let variant = options.variant;
        let (fx1, fz1, torque, force_y2) = self.dual_loads(poses, sums);
        let power = self.dual_power(kin, poses, &torque, &force_y2, variant);

        // Balance (eqs 5–6) with F̄0 = R_γᵀ F̄1 on both wings.
        let rad = std::f64::consts::PI / 180.0;
        let (sg, cg) = (D::variable(kin.stroke_plane_deg, 3) * rad).sin_cos();
        let speed = D::variable(cond.speed_ms, 6);
        let (m, g) = (bird.body_mass_kg, bird.gravity_m_s2);
        let beta = cond.descent_deg.to_radians();
        let drag = speed
            * speed
            * (0.5
                * bird.air_density_kg_m3
                * bird.body_frontal_area_m2
                * bird.body_drag_coefficient);
        let fx_residual =
            (cg * fx1 + sg * fz1) * 2.0 - drag - (m * cond.acceleration_ms2 - m * g * beta.sin());
        let fz_residual = (cg * fz1 - sg * fx1) * 2.0 - m * g * beta.cos();

        // The fixed point: H = 2ρ A_d |V1 + v| v − 2 F̄1 = 0 (eqs 56, 60).
        let dv = if variant.has_induced_velocity() && variant.has_aerodynamics() {
            self.fixed_point_derivative(kin, speed, (sg, cg), [fx1, fz1], v)
        } else {
            [[0.0; 2]; 7]
        };
        let total = |y: D| -> [f64; 7] {
            std::array::from_fn(|x| {
                y.tangent[x] + y.tangent[7] * dv[x][0] + y.tangent[8] * dv[x][1]
            })
        };
        Gradient {
            power_w: total(power),
            fx_residual_n: total(fx_residual),
            fz_residual_n: total(fz_residual),
        }
    }

    /// Mean force on one wing in stroke-plane axes `(F̄x1, F̄z1)` (eq 49),
    /// and the torque (eq 48) and spanwise force per time point.
    fn dual_loads(&self, poses: &[Pose], sums: &[[[D; 4]; 2]]) -> (D, D, Vec<D>, Vec<D>) {
        let n_t = poses.len();
        let mean = |x: D| x * (1.0 / n_t as f64);
        let zero = D::constant(0.0);
        let (mut fx1, mut fz1) = (zero, zero);
        let mut torque = Vec::with_capacity(n_t);
        let mut force_y2 = Vec::with_capacity(n_t);
        let wrist = self.elements.wrist_m;
        for (pose, s) in poses.iter().zip(sums) {
            let (mut t, mut fy) = (zero, zero);
            for g in 0..2 {
                let [sfx, sfz, srfx, srfz] = s[g];
                let m = &pose.to_blade[g];
                fx1 = fx1 + sfx * m[0][0] + sfz * m[2][0];
                fz1 = fz1 + sfx * m[0][2] + sfz * m[2][2];
                let b = &pose.elevation_to_blade[g];
                fy = fy + sfx * b[0][1] + sfz * b[2][1];
                let r_f2z = srfx * b[0][2] + srfz * b[2][2];
                t = if g == 0 {
                    t + pose.e * r_f2z
                } else {
                    let f2z = sfx * b[0][2] + sfz * b[2][2];
                    let r_f2y = srfx * b[0][1] + srfz * b[2][1];
                    t + pose.e * pose.cos_sigma * r_f2z + pose.e * f2z * wrist
                        - pose.cos_theta * pose.e * pose.sin_sigma * r_f2y
                };
            }
            torque.push(t);
            force_y2.push(fy);
        }
        (mean(fx1), mean(fz1), torque, force_y2)
    }

    /// `dv*/dx = −(∂H/∂v)⁻¹ ∂H/∂x` at the momentum fixed point
    /// `H = 2ρ A_d |V1 + v| v − 2 F̄1 = 0` (eqs 56, 60; module doc, step 4):
    /// per variable `x`, `(dv_x1, dv_z1)`. `speed` and `(sin γ, cos γ)` are
    /// the dual numbers of the balance, `force` is `(F̄x1, F̄z1)`.
    fn fixed_point_derivative(
        &self,
        kin: &Kinematics,
        speed: D,
        (sg, cg): (D, D),
        force: [D; 2],
        v: [f64; 2],
    ) -> [[f64; 2]; 7] {
        let bird = &self.bird;
        let rad = std::f64::consts::PI / 180.0;
        let [fx1, fz1] = force;
        let phi = D::variable(kin.elevation_deg, ELEVATION) * rad;
        let one_degree = 1f64.to_radians();
        // max(Φ, 1°): mean of the one-sided slopes at Φ = 1°.
        let amplitude = if phi.value > one_degree {
            phi
        } else if phi.value < one_degree {
            D::constant(one_degree)
        } else {
            phi.chain(one_degree, 0.5)
        };
        let disk = amplitude * (2.0 * bird.wing_length_m * bird.wing_length_m);
        let vi = [D::variable(v[0], 7), D::variable(v[1], 8)];
        let (ux, uz) = (speed * cg + vi[0], speed * sg + vi[1]);
        let u = (ux * ux + uz * uz).sqrt();
        let k = disk * u * (2.0 * bird.air_density_kg_m3);
        let h = [k * vi[0] - fx1 * 2.0, k * vi[1] - fz1 * 2.0];
        let (a, b, c, d) = (
            h[0].tangent[7],
            h[0].tangent[8],
            h[1].tangent[7],
            h[1].tangent[8],
        );
        let det = a * d - b * c;
        std::array::from_fn(|x| {
            let (r0, r1) = (-h[0].tangent[x], -h[1].tangent[x]);
            [(d * r0 - b * r1) / det, (a * r1 - c * r0) / det]
        })
    }
}
