//! Exact derivatives of an evaluation with respect to the kinematic
//! variables and the speed: [`WingModel::evaluate_with_gradient`].
//!
//! Forward mode with dual numbers (`model/dual.rs`) of nine tangents: the seven variables
//! `x = (f, Φ, Θ, γ, E, T_d, V)` and the induced velocity `v = (v_x1, v_z1)`.
//!
//! 1. The beat (eqs 69–71 with the `T_d` transform, the rotations of eqs
//!    11–13 and 45, the paths and their central differences, eqs 37–45) is
//!    sampled again in dual numbers, per time point (`Pose`); the group
//!    velocities `u4 = V(t) + M(t) v + λ P(t)` then carry their derivatives.
//! 2. One blade-element pass at the converged `v` sums every element's local
//!    Jacobian (`model/element_loads.rs`) weighted by `λ⁰, λ¹, λ²`; the
//!    derivatives of the group sums `ΣF_4`, `ΣλF_4` follow per time point,
//!    `d(ΣF) = E⁰ dV + E¹ dP` (neighbouring time points for added mass), plus
//!    the loads' own dependence on the element area `e Δr` and on `1/2Δt`.
//! 3. Mean force (eq 49), torque (eq 48), power (eqs 22–26) and the balance
//!    (eqs 5–6) in dual numbers.
//! 4. The momentum fixed point: the converged `v*` solves
//!    `H(v, x) = 2ρ A_d |V1 + v| v − 2F̄1(v, x) = 0` (eqs 56, 60), so by the
//!    implicit-function theorem `dv*/dx = −(∂H/∂v)⁻¹ ∂H/∂x` — the derivative
//!    of the fixed point itself, not of the iteration's passes — and every
//!    output `y(v*, x)` has `dy/dx = ∂y/∂x + ∂y/∂v dv*/dx`.
//!
//! # Kinks
//!
//! The power has `|·|` in it (eqs 22–25): `|φ̇ (I φ̈ − T_a)|` and
//! `|(m_w ÿ2 − F_y2) ẏ2|`. Where a factor crosses zero between time points
//! the derivative is the ordinary one. Where a factor *is* zero at a time
//! point (`φ̇ = 0` at the turning points of a symmetric beat, to rounding;
//! the disk area `A_d = 2 max(Φ, 1°) l*²` at `Φ = 1°`) the derivative of
//! `|·|` or `max` there is the mean of its one-sided derivatives, which is
//! what central differences converge to. On the boundary of a variable's
//! range, where the factor vanishes identically (`Φ = 0`: `φ̇ ≡ 0`; `E = 1`:
//! `ẏ2 ≡ 0`), there is only one side: the derivative is the one-sided one
//! from inside the range (what a one-sided difference sees). At `f = 0` the
//! model holds the wing at `τ = 0` (a different branch from any `f > 0`, so
//! the value jumps there): the gradient is the held wing's, `∂/∂f = 0`.
//!
//! Inside the ranges the power is only piecewise smooth: wherever a factor
//! of a `|·|` passes through zero at a time point as the variables change,
//! it has a kink, and the gradient is the ordinary derivative on the side
//! the point is on (a one-sided derivative of the whole). For example in
//! `T_d`, the elevation's central difference `φ̇` (eq 39) at time point `m`
//! vanishes where the bottom of the stroke lies midway between time points
//! `m − 1` and `m + 1`, at `T_d = (m − 1)/(N_t − 2)`; central differences
//! whose stencil straddles such a kink mix the two sides
//! (`tests/gradient.rs`). Minima of the power often lie on kinks, which is
//! why the optimiser's refinement takes central differences (`study::run`).
//!
//! A zero factor "to rounding" is one below `4ε` times the magnitudes its
//! central difference subtracts (for the muscle torque and force, plus `4ε`
//! of the aerodynamic term): in the inertia-only variant `I φ̈` and `m_w ÿ2`
//! vanish at the turning points of a symmetric beat too.

use super::dual::Dual;
use super::element_loads::JacobianSums;
use super::error::RangeError;
use super::evaluate::{EvalOptions, WingModel};
use super::kinematics::{transformed_phase, FlightCondition, Kinematics};
use super::result::Evaluation;
use super::variant::Variant;
use super::workspace::{with_thread_workspace, Workspace};

/// Tangents: the seven variables, then `v_x1`, `v_z1`.
const N: usize = 9;
type D = Dual<N>;

// Indices in a gradient row (the order of [`Gradient`]).
const ELEVATION: usize = 1;
/// A difference below this times the magnitudes it subtracts is zero to
/// rounding (module doc).
const ROUNDING: f64 = 4.0 * f64::EPSILON;
const EXTENSION: usize = 4;

/// Derivatives of an evaluation with respect to, in this order,
/// `f` (Hz), `Φ`, `Θ`, `γ` (degrees), `E`, `T_d` and `V` (m/s): the fields of
/// [`Kinematics`] in declaration order, then [`FlightCondition::speed_ms`];
/// per unit of each.
#[derive(Debug, Clone, PartialEq)]
pub struct Gradient {
    /// Of the bird's mean power [`Evaluation::power_w`] (W per unit).
    pub power_w: [f64; 7],
    /// Of the axial balance residual [`Evaluation::fx_residual_n`] (N per unit).
    pub fx_residual_n: [f64; 7],
    /// Of the normal balance residual [`Evaluation::fz_residual_n`] (N per unit).
    pub fz_residual_n: [f64; 7],
}

/// Per time point, in dual numbers: what steps 2–3 need of the beat.
struct Pose {
    /// Extension `e`, `cos σ`, `sin σ`, `cos θ`, elevation `φ`.
    e: D,
    cos_sigma: D,
    sin_sigma: D,
    cos_theta: D,
    phi: D,
    /// Stroke-plane → blade axes, arm and hand (`R_θ R_φ`, `R_σ R_θ R_φ`).
    to_blade: [[[D; 3]; 3]; 2],
    /// Elevation → blade axes (`R_θ`, `R_σ R_θ`).
    elevation_to_blade: [[[D; 3]; 3]; 2],
    /// Group velocity at zero lever without `v_i`, and per unit lever.
    offset: [[D; 3]; 2],
    per_lever: [[D; 3]; 2],
}

impl WingModel {
    /// [`evaluate`](Self::evaluate) and the exact gradient of power and of
    /// the two balance residuals (module doc). Always computed with
    /// [`Kernel::Fast`](super::Kernel::Fast)'s loads; `options.histories` is
    /// ignored.
    pub fn evaluate_with_gradient(
        &self,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        options: &EvalOptions,
    ) -> Result<(Evaluation, Gradient), RangeError> {
        with_thread_workspace(|ws| self.gradient_with(kinematics, condition, options, ws))
    }

    fn gradient_with(
        &self,
        kin: &Kinematics,
        cond: &FlightCondition,
        options: &EvalOptions,
        ws: &mut Workspace,
    ) -> Result<(Evaluation, Gradient), RangeError> {
        let options = EvalOptions {
            histories: false,
            ..*options
        };
        let eval = self.evaluate_with(kin, cond, &options, ws)?;
        let variant = options.variant;
        let v = eval.induced_velocity_ms;
        if variant.has_aerodynamics() {
            self.derivative_pass(ws, v, variant);
        }
        let poses = self.poses(kin, cond);
        let sums = self.dual_sums(ws, &poses, v, kin.frequency_hz, variant);
        Ok((eval, self.assemble(kin, cond, &poses, &sums, v, &options)))
    }

    /// Step 1 in dual numbers (module doc), mirroring `Beat::sample` and
    /// `velocity_fields`.
    fn poses(&self, kin: &Kinematics, cond: &FlightCondition) -> Vec<Pose> {
        let n_t = self.resolution.timesteps;
        let var = |value: f64, k: usize| D::variable(value, k);
        let (f, amp_phi, amp_theta) = (
            var(kin.frequency_hz, 0),
            var(kin.elevation_deg, 1),
            var(kin.pronation_deg, 2),
        );
        let (gamma, ext, td, speed) = (
            var(kin.stroke_plane_deg, 3),
            var(kin.extension, 4),
            var(kin.downstroke_ratio, 5),
            var(cond.speed_ms, 6),
        );
        let rad = std::f64::consts::PI / 180.0;
        let flapping = kin.frequency_hz > 0.0;
        let sigma_max = self.bird.max_circumduction_deg.to_radians();
        let (sg, cg) = (gamma * rad).sin_cos();
        let wrist = self.elements.wrist_m;
        // Joint angles, rotations and paths per unit lever, P and H.
        let mut paths = Vec::with_capacity(n_t);
        let mut poses = Vec::with_capacity(n_t);
        for n in 0..n_t {
            let p = n as f64 / n_t as f64;
            let tau = if flapping {
                // p′ of `transformed_phase`, with its T_d derivative.
                let value = std::f64::consts::TAU * transformed_phase(p, kin.downstroke_ratio);
                let phase = if p < kin.downstroke_ratio {
                    D::constant(p) / (td * 2.0)
                } else {
                    (D::constant(p) - td) / ((D::constant(1.0) - td) * 2.0) + 0.5
                };
                D {
                    value,
                    ..phase * std::f64::consts::TAU
                }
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
            let circumducted = |m: [[D; 3]; 3]| {
                let row = |k: usize| {
                    [
                        m[0][k],
                        cs * m[1][k] + ss * m[2][k],
                        cs * m[2][k] - ss * m[1][k],
                    ]
                };
                let cols = [row(0), row(1), row(2)];
                three(|i| three(|k| cols[k][i]))
            };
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
                to_blade: [arm, circumducted(arm)],
                elevation_to_blade: [pronation, circumducted(pronation)],
                offset: [[zero; 3]; 2],
                per_lever: [[zero; 3]; 2],
            });
        }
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
        poses
    }

    /// Step 2: the group sums `ΣF_x4, ΣF_z4, ΣλF_x4, ΣλF_z4` per group and
    /// time point, in dual numbers (module doc).
    fn dual_sums(
        &self,
        ws: &Workspace,
        poses: &[Pose],
        v: [f64; 2],
        frequency_hz: f64,
        variant: Variant,
    ) -> Vec<[[D; 4]; 2]> {
        let n_t = poses.len();
        let zero = [[D::constant(0.0); 4]; 2];
        if !variant.has_aerodynamics() {
            return vec![zero; n_t];
        }
        let induced = if variant.has_induced_velocity() {
            [D::variable(v[0], 7), D::variable(v[1], 8)]
        } else {
            [D::constant(0.0); 2]
        };
        // Velocity at zero lever including v_i (eqs 43–44), per group.
        let velocities: Vec<[[D; 3]; 2]> = poses
            .iter()
            .map(|p| {
                let group = |g: usize| {
                    let m = &p.to_blade[g];
                    three(|a| p.offset[g][a] + m[a][0] * induced[0] + m[a][2] * induced[1])
                };
                [group(0), group(1)]
            })
            .collect();
        let velocity = |n: usize, g: usize| -> [D; 3] { velocities[n][g] };
        let rate = &ws.fast.added_mass_rate;
        // Σ_j λ_jᵏ c_j² per group, k ≤ 2 (the constant ∓m_h entries).
        let mut chord_moments = [[0.0; 3]; 2];
        if variant.has_added_mass() {
            for (j, c) in self.elements.chord_m.iter().enumerate() {
                let (hand, lever) = self.lever(j);
                let m = &mut chord_moments[usize::from(hand)];
                for (k, m) in m.iter_mut().enumerate() {
                    *m += c * c * lever.powi(k as i32);
                }
            }
        }
        // d ln(1/2Δt) = d ln f.
        let mut d_ln_rate = [0.0; N];
        if frequency_hz > 0.0 {
            d_ln_rate[0] = 1.0 / frequency_hz;
        }
        let mut out = vec![zero; n_t];
        for (n, sums) in out.iter_mut().enumerate() {
            let (p, q) = ((n + n_t - 1) % n_t, (n + 1) % n_t);
            for g in 0..2 {
                let jac: &JacobianSums = &ws.fast.jacobian[g];
                let field = &ws.groups[g];
                let (vel, per) = (
                    [velocity(p, g), velocity(n, g), velocity(q, g)],
                    [
                        poses[p].per_lever[g],
                        poses[n].per_lever[g],
                        poses[q].per_lever[g],
                    ],
                );
                // Tangent of Σ λᵏ J du with du = dV + λ dP: Eᵏ dV + Eᵏ⁺¹ dP.
                let term = |k: usize, e: usize, at: usize, axis: usize| -> [f64; N] {
                    let (a, b) = (jac.entries[k][e][n], jac.entries[k + 1][e][n]);
                    std::array::from_fn(|t| {
                        a * vel[at][axis].tangent[t] + b * per[at][axis].tangent[t]
                    })
                };
                let mh = |k: usize| rate[n] * chord_moments[g][k];
                for (slot, (k, fz)) in [(0, false), (0, true), (1, false), (1, true)]
                    .into_iter()
                    .enumerate()
                {
                    let mut t = [0.0; N];
                    let mut add = |d: [f64; N]| t.iter_mut().zip(d).for_each(|(t, d)| *t += d);
                    let base = if fz { 3 } else { 0 };
                    for axis in 0..3 {
                        add(term(k, base + axis, 1, axis));
                    }
                    if fz {
                        let (a, b) = (mh(k), mh(k + 1));
                        add(std::array::from_fn(|i| {
                            a * (vel[0][2].tangent[i] - vel[2][2].tangent[i])
                                + b * (per[0][2].tangent[i] - per[2][2].tangent[i])
                        }));
                    } else {
                        add(term(k, 6, 0, 0));
                        add(term(k, 7, 0, 2));
                        add(term(k, 8, 2, 0));
                        add(term(k, 9, 2, 2));
                    }
                    // The loads' own dependence on e Δr (all) and 1/2Δt (added mass).
                    let value = field.sums[slot][n];
                    let added = jac.added_mass[slot][n];
                    let e = &poses[n].e;
                    for i in 0..N {
                        t[i] += value * e.tangent[i] / e.value + added * d_ln_rate[i];
                    }
                    sums[g][slot] = D { value, tangent: t };
                }
            }
        }
        out
    }

    /// Steps 3–4: outputs and the implicit-function derivative (module doc).
    fn assemble(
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
        let n_t = poses.len();
        let mean = |x: D| x * (1.0 / n_t as f64);
        let zero = D::constant(0.0);
        // Mean force on one wing in stroke-plane axes (eq 49), torque (eq 48)
        // and spanwise force per time point.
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
        let (fx1, fz1) = (mean(fx1), mean(fz1));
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

    /// Mean power of the bird, both wings (eqs 22–26), in dual numbers; the
    /// kinks as the module doc says.
    fn dual_power(
        &self,
        kin: &Kinematics,
        poses: &[Pose],
        torque: &[D],
        force_y2: &[D],
        variant: Variant,
    ) -> D {
        let bird = &self.bird;
        let n_t = poses.len();
        let zero = D::constant(0.0);
        let half_rate = if kin.frequency_hz > 0.0 {
            D::variable(kin.frequency_hz, 0) * (0.5 * n_t as f64)
        } else {
            zero
        };
        let wing_mass = if variant.has_inertia() {
            bird.wing_mass_kg
        } else {
            0.0
        };
        let aero = if variant.has_aerodynamics() { 1.0 } else { 0.0 };
        let y2 = |n: usize| poses[n % n_t].e * bird.radius_of_gyration_m;
        // Central differences (eq 39 and the second difference), and the
        // size of the terms a first difference subtracts (for "zero to
        // rounding").
        let rates = |q: &dyn Fn(usize) -> D, n: usize| {
            let (p, c, x) = (q(n + n_t - 1), q(n), q(n + 1));
            let inverse_dt2 = half_rate * half_rate * 4.0;
            let first = (x - p) * half_rate;
            let second = (x - c * 2.0 + p) * inverse_dt2;
            let (a, b, m) = (p.value.abs(), x.value.abs(), c.value.abs());
            let rounding = [
                ROUNDING * (a + b) * half_rate.value,
                ROUNDING * (a + 2.0 * m + b) * inverse_dt2.value,
            ];
            (first, second, rounding)
        };
        let phi = |n: usize| poses[n % n_t].phi;
        let mut total = zero;
        for n in 0..n_t {
            let (phi_dot, phi_ddot, phi_rounding) = rates(&phi, n);
            let (y_dot, y_ddot, y_rounding) = rates(&y2, n);
            let inertia = y2(n) * y2(n) * wing_mass; // eqs 17–18
            let muscle_torque = inertia * phi_ddot - torque[n] * aero;
            let muscle_force = y_ddot * wing_mass - force_y2[n] * aero;
            let torque_rounding =
                inertia.value * phi_rounding[1] + ROUNDING * torque[n].value.abs();
            let force_rounding = wing_mass * y_rounding[1] + ROUNDING * force_y2[n].value.abs();
            let on_bound = |at: bool, k: usize, side: f64| at.then_some((k, side));
            let rotation = magnitude(
                phi_dot,
                phi_rounding[0],
                on_bound(kin.elevation_deg == 0.0, ELEVATION, 1.0),
            ) * magnitude(muscle_torque, torque_rounding, None); // eqs 22–23
            let retraction = magnitude(muscle_force, force_rounding, None)
                * magnitude(
                    y_dot,
                    y_rounding[0],
                    on_bound(kin.extension == 1.0, EXTENSION, -1.0),
                ); // eq 25
            total = total + rotation + retraction;
        }
        total * (2.0 / n_t as f64)
    }
}

/// `|x|` with the derivative conventions of the module doc: `x` within
/// `rounding` of zero is a kink (mean of the one-sided derivatives, 0), or,
/// with `boundary = (k, s)`, the point is on the boundary of variable `k`'s
/// range with the range on side `s` (±1): the one-sided derivative from
/// inside, `s |∂x/∂x_k|`.
fn magnitude(x: D, rounding: f64, boundary: Option<(usize, f64)>) -> D {
    if x.value.abs() > rounding {
        return x.abs_with_sign(x.value.signum());
    }
    let mut tangent = [0.0; N];
    if let Some((k, side)) = boundary {
        tangent[k] = side * x.tangent[k].abs();
    }
    D {
        value: x.value.abs(),
        tangent,
    }
}

/// `[f(0), f(1), f(2)]`: built in place (`std::array::from_fn` copies each
/// dual number through a guard, which cost a sixth of a gradient in memmove).
fn three<T>(mut f: impl FnMut(usize) -> T) -> [T; 3] {
    [f(0), f(1), f(2)]
}
