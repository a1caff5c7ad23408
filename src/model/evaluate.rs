//! The inverse dynamic wing model: one wingbeat in, mean loads and power out
//! (thesis §4.2.3–4.2.8; conventions of docs/model.md).
//!
//! Per evaluation:
//! 1. sample the joint trajectories (eqs 69–71 with the `T_d` phase transform);
//! 2. place the control points on the retracting wing (eq 37) and rotate them to
//!    freestream axes, `p0 = R_γᵀ R_φᵀ R_θᵀ p3` (eq 38);
//! 3. element velocities by periodic central differences (eq 39) plus the
//!    freestream, `u0 = V∞ x̂0 + ṗ0` (eq 42), and in blade axes
//!    `u4 = R_σ R_θ R_φ (R_γ u0 + v_i)` (eqs 43–44);
//! 4. blade-element loads with added mass (eqs 27–35), summed to the mean force
//!    in stroke-plane axes, and the momentum-theory induced velocity (eqs 56, 60),
//!    iterated to `|Δv_i| < 1e-9 m/s`;
//! 5. aerodynamic torque (eq 48), inertial and retraction power (eqs 22–26).
//!
//! Everything that does not depend on `v_i` is computed once per evaluation
//! (`model/beat.rs`: steps 1–3, with the element velocities as two
//! per-group fields linear in the lever); a blade-element pass then costs
//! about 60 flops per element and time point with the default kernel
//! (`model/element_loads.rs`, [`Kernel::Fast`]), or one square root, two
//! divisions and about ninety flops with the previous one ([`kernel`],
//! [`Kernel::Reference`]). Scratch memory lives in a [`Workspace`]. The
//! exact gradient is `model/gradient.rs`.

use nalgebra::Matrix3;

use super::beat::{self, Beat, GroupField, Mat};
use super::bird::Bird;
use super::dynamics::HistoryContext;
use super::error::RangeError;
use super::fast_pass::Kernel;
use super::kernel;
use super::kinematics::{FlightCondition, Kinematics};
use super::momentum::{
    disk_area_m2, induced_velocity, momentum_map_jacobian, solve_fixed_point, solve_from,
    solve_near, Convergence, FirstPass, MomentumMethod, MomentumStart,
};
use super::planform::Elements;
use super::result::Evaluation;
use super::section::SectionModel;
use super::variant::{Resolution, Variant};
use super::workspace::{with_thread_workspace, Loads, Workspace};

/// Tolerance of the blade-element ↔ momentum iteration, `|Δv_i|` (m/s).
pub const MOMENTUM_TOLERANCE_MS: f64 = 1e-9;
/// Most blade-element passes the momentum iteration may use.
pub const MAX_MOMENTUM_PASSES: usize = 60;

/// Options of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvalOptions {
    /// Which physics to include.
    pub variant: Variant,
    /// Also return time histories (slightly slower).
    pub histories: bool,
    /// Tolerance of the momentum iteration `|Δv_i|` (m/s); default
    /// [`MOMENTUM_TOLERANCE_MS`]. The optimiser asks for 1e-12 so that its
    /// finite-difference gradients see no iteration noise.
    pub momentum_tolerance_ms: f64,
}

impl Default for EvalOptions {
    fn default() -> Self {
        EvalOptions {
            variant: Variant::Full,
            histories: false,
            momentum_tolerance_ms: MOMENTUM_TOLERANCE_MS,
        }
    }
}

/// A bird's wing laid out at a given resolution, ready to evaluate wingbeats.
///
/// Construction validates the bird and the resolution; evaluation is pure and
/// thread-safe (`&self`), so one model serves every start of an optimisation.
#[derive(Debug, Clone)]
pub struct WingModel {
    pub(super) bird: Bird,
    pub(super) elements: Elements,
    pub(super) resolution: Resolution,
    pub(super) section: SectionModel,
    pub(super) kernel: Kernel,
    pub(super) momentum: MomentumMethod,
}

pub(super) fn to_array(m: &Matrix3<f64>) -> Mat {
    [
        [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
        [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
        [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
    ]
}

/// What the momentum iteration of one evaluation solves for: the wingbeat
/// and condition (whose beat is in the workspace), the physics, the disk
/// area and the tolerance `|Δv_i|` (m/s).
#[derive(Clone, Copy)]
struct MomentumProblem<'a> {
    kinematics: &'a Kinematics,
    condition: &'a FlightCondition,
    variant: Variant,
    disk_area: f64,
    tolerance: f64,
}

/// Per element and time point `[n * N_j + j]`, recorded for the histories.
pub(super) struct ElementRecord {
    /// Angle of attack α (rad).
    pub(super) alpha_rad: Vec<f64>,
    /// Local speed |u4| (m/s).
    pub(super) speed_ms: Vec<f64>,
}

impl WingModel {
    /// Lay out `bird`'s wing at `resolution`.
    pub fn new(bird: &Bird, resolution: Resolution) -> Result<WingModel, RangeError> {
        resolution.validate()?;
        bird.validate()?;
        Ok(WingModel {
            bird: bird.clone(),
            elements: Elements::new(bird, resolution.elements),
            resolution,
            section: SectionModel::new(&bird.section),
            kernel: Kernel::default(),
            momentum: MomentumMethod::default(),
        })
    }

    /// This model with blade-element kernel `kernel` (the default is
    /// [`Kernel::Fast`]; [`Kernel::Reference`] is the previous kernel, kept
    /// for side-by-side measurements).
    pub fn with_kernel(mut self, kernel: Kernel) -> WingModel {
        self.kernel = kernel;
        self
    }

    /// The kernel this model evaluates with.
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// This model with the momentum iteration `momentum` (the default is
    /// [`MomentumMethod::Broyden`]; [`MomentumMethod::Newton`] starts from
    /// the exact `∂F̄1/∂v` of the first pass, fewer passes but not yet
    /// cheaper, docs/performance.md). Both converge to the same fixed point
    /// within the tolerance. With [`Kernel::Reference`] the iteration is
    /// always Broyden's from `−I` (only the fast kernel computes `∂F̄1/∂v`).
    pub fn with_momentum(mut self, momentum: MomentumMethod) -> WingModel {
        self.momentum = momentum;
        self
    }

    /// The momentum iteration this model evaluates with.
    pub fn momentum(&self) -> MomentumMethod {
        self.momentum
    }

    /// The bird this model was built for.
    pub fn bird(&self) -> &Bird {
        &self.bird
    }

    /// The resolution of this model.
    pub fn resolution(&self) -> Resolution {
        self.resolution
    }

    /// The blade elements.
    pub fn elements(&self) -> &Elements {
        &self.elements
    }

    /// Evaluate one wingbeat. Errors only for inputs outside the model's range;
    /// a momentum iteration that does not converge is reported in the result
    /// (`converged == false`), never hidden.
    ///
    /// Uses a scratch [`Workspace`] kept per thread; see
    /// [`evaluate_with`](Self::evaluate_with) to pass one explicitly.
    pub fn evaluate(
        &self,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        options: &EvalOptions,
    ) -> Result<Evaluation, RangeError> {
        self.evaluate_from(kinematics, condition, options, None)
            .map(|(evaluation, _)| evaluation)
    }

    /// [`evaluate`](Self::evaluate) with the momentum iteration started
    /// from `start`, where the iteration of a nearby evaluation ended
    /// ([`solve_near`]; `None`: from the balance guess, as `evaluate`), and
    /// where this one's ended, to start the next from. The optimiser's
    /// finite-difference gradients start each perturbed point from its base
    /// point's end: two or three passes instead of six to nine, the same
    /// fixed point within the tolerance.
    pub fn evaluate_from(
        &self,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        options: &EvalOptions,
        start: Option<&MomentumStart>,
    ) -> Result<(Evaluation, MomentumStart), RangeError> {
        with_thread_workspace(|ws| {
            self.evaluate_from_with(kinematics, condition, options, start, ws)
        })
    }

    /// [`evaluate`](Self::evaluate) with the caller's scratch memory. The
    /// result does not depend on what `workspace` held before.
    pub fn evaluate_with(
        &self,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        options: &EvalOptions,
        workspace: &mut Workspace,
    ) -> Result<Evaluation, RangeError> {
        self.evaluate_from_with(kinematics, condition, options, None, workspace)
            .map(|(evaluation, _)| evaluation)
    }

    /// [`evaluate_from`](Self::evaluate_from) with the caller's scratch
    /// memory, which the result does not depend on.
    pub fn evaluate_from_with(
        &self,
        kinematics: &Kinematics,
        condition: &FlightCondition,
        options: &EvalOptions,
        start: Option<&MomentumStart>,
        workspace: &mut Workspace,
    ) -> Result<(Evaluation, MomentumStart), RangeError> {
        kinematics.validate()?;
        condition.validate()?;
        let ws = workspace;
        let variant = options.variant;
        let bird = &self.bird;
        let n_t = self.resolution.timesteps;
        ws.beat.sample(
            kinematics,
            n_t,
            bird.max_circumduction_deg.to_radians(),
            self.elements.width_m,
        );
        beat::velocity_fields(
            &ws.beat,
            condition.speed_ms,
            self.elements.wrist_m,
            &mut ws.paths,
            &mut ws.groups,
        );
        ws.element_loads.resize(kernel::scratch_len(n_t), 0.0);
        // Every pass overwrites `force1` (and `finish_loads` zeroes it without
        // aerodynamics), so only its length is set here.
        for v in ws.loads.force1.iter_mut() {
            v.resize(n_t, 0.0);
        }

        let disk_area = disk_area_m2(kinematics.elevation_deg.to_radians(), bird.wing_length_m);
        let (end, convergence) = if !variant.has_aerodynamics() {
            (MomentumStart::at([0.0, 0.0]), trivially_converged())
        } else if !variant.has_induced_velocity() {
            match self.kernel {
                Kernel::Reference => self.blade_pass(ws, [0.0, 0.0], variant),
                Kernel::Fast => self.fast_pass(ws, [0.0, 0.0], variant),
            };
            (MomentumStart::at([0.0, 0.0]), trivially_converged())
        } else {
            let problem = MomentumProblem {
                kinematics,
                condition,
                variant,
                disk_area,
                tolerance: options.momentum_tolerance_ms,
            };
            self.solve_momentum(ws, &problem, start)
        };
        let induced = end.v;
        // The last pass was at `induced` (solve_fixed_point guarantees it), so
        // the group sums belong to the converged state.
        self.finish_loads(ws, variant.has_aerodynamics());

        let alpha_record = (options.histories).then(|| self.record_elements(ws, induced, variant));

        let mut eval = self.dynamics(kinematics, condition, ws, variant);
        eval.induced_velocity_ms = induced;
        eval.disk_area_m2 = disk_area;
        eval.set_convergence(convergence);
        if let Some(alpha) = alpha_record {
            let context = HistoryContext {
                kinematics,
                condition,
                eval: &eval,
                variant,
            };
            eval.histories = Some(self.histories(&context, ws, alpha));
        }
        Ok((eval, end))
    }

    /// The blade-element ↔ momentum iteration (Fig 17) of `problem`, from
    /// `start` if given ([`solve_near`]), otherwise from the balance guess
    /// by [`Self::momentum`]'s method.
    fn solve_momentum(
        &self,
        ws: &mut Workspace,
        problem: &MomentumProblem,
        start: Option<&MomentumStart>,
    ) -> (MomentumStart, Convergence) {
        let MomentumProblem {
            kinematics,
            condition,
            variant,
            disk_area,
            tolerance,
        } = *problem;
        let gamma = kinematics.stroke_plane_deg.to_radians();
        let speed = condition.speed_ms;
        let freestream1 = [speed * gamma.cos(), speed * gamma.sin()]; // R_γ V∞ x̂0
        let rho = self.bird.air_density_kg_m3;
        // Both wings: x1 and z1 double, y1 cancels.
        let momentum = |f1: [f64; 2]| {
            induced_velocity([2.0 * f1[0], 2.0 * f1[1]], freestream1, rho, disk_area)
        };
        let max = MAX_MOMENTUM_PASSES;
        if let Some(start) = start {
            return match self.kernel {
                Kernel::Reference => solve_near(start, tolerance, max, |v| {
                    momentum(self.blade_pass(ws, v, variant))
                }),
                Kernel::Fast => solve_near(start, tolerance, max, |v| {
                    momentum(self.fast_pass(ws, v, variant))
                }),
            };
        }
        // Start from the induced velocity the balance force would induce: the
        // optimiser evaluates near balance, where this is within a few per
        // cent of the answer; elsewhere it is as good a start as zero.
        let guess = self.balance_guess(kinematics, condition, freestream1, disk_area);
        match (self.kernel, self.momentum) {
            (Kernel::Reference, _) => solve_fixed_point(guess, tolerance, max, |v| {
                momentum(self.blade_pass(ws, v, variant))
            }),
            (Kernel::Fast, MomentumMethod::Broyden) => {
                solve_fixed_point(guess, tolerance, max, |v| {
                    momentum(self.fast_pass(ws, v, variant))
                })
            }
            (Kernel::Fast, MomentumMethod::Newton) => {
                let (force, force_jacobian) = self.newton_pass(ws, guess, variant);
                let g = momentum(force);
                let both_wings = force_jacobian.map(|d| 2.0 * d);
                let first = FirstPass {
                    v: guess,
                    g,
                    jacobian: momentum_map_jacobian(g, both_wings, freestream1, rho, disk_area),
                };
                solve_from(first, tolerance, max, |v| {
                    momentum(self.fast_pass(ws, v, variant))
                })
            }
        }
    }

    /// Momentum-theory induced velocity for the force the bird balance requires.
    fn balance_guess(
        &self,
        kin: &Kinematics,
        cond: &FlightCondition,
        freestream1: [f64; 2],
        disk_area: f64,
    ) -> [f64; 2] {
        let bird = &self.bird;
        let speed = cond.speed_ms;
        let beta = cond.descent_deg.to_radians();
        let m = bird.body_mass_kg;
        let g = bird.gravity_m_s2;
        let drag = 0.5
            * bird.air_density_kg_m3
            * speed
            * speed
            * bird.body_frontal_area_m2
            * bird.body_drag_coefficient;
        let fx0 = drag + m * cond.acceleration_ms2 - m * g * beta.sin();
        let fz0 = m * g * beta.cos();
        let (sg, cg) = kin.stroke_plane_deg.to_radians().sin_cos();
        // F1 = R_γ F0 (x and z rows).
        let f1 = [cg * fx0 - sg * fz0, sg * fx0 + cg * fz0];
        induced_velocity(f1, freestream1, bird.air_density_kg_m3, disk_area)
    }

    /// Whether element `j` is on the hand, and its lever `λ` (`r` on the arm,
    /// `r − w` on the hand).
    #[inline(always)]
    pub(super) fn lever(&self, j: usize) -> (bool, f64) {
        let hand = self.elements.is_hand(j);
        let r = self.elements.span_m[j];
        (hand, if hand { r - self.elements.wrist_m } else { r })
    }

    /// Set the groups' velocity at zero lever to `offset + M v`, with `M`
    /// the stroke-plane → blade rotation and `v = (v_x1, 0, v_z1)` (eqs 43–44).
    #[inline(always)]
    pub(super) fn set_induced_velocity(ws: &mut Workspace, v: [f64; 2]) {
        let n_t = ws.beat.len();
        for (g, field) in ws.groups.iter_mut().enumerate() {
            let m = &ws.beat.to_blade[g];
            for axis in 0..3 {
                let (m0, m2) = (&m.entry(axis, 0)[..n_t], &m.entry(axis, 2)[..n_t]);
                let offset = &field.offset[axis][..n_t];
                let velocity = &mut field.velocity[axis][..n_t];
                for n in 0..n_t {
                    velocity[n] = offset[n] + (m0[n] * v[0] + m2[n] * v[1]);
                }
            }
        }
    }

    /// Step 4: one blade-element pass at induced velocity `v = (v_x1, v_z1)`.
    ///
    /// Fills the group sums and the per-time-point force on one wing in
    /// stroke-plane axes, and returns the mean force on one wing in
    /// stroke-plane axes, `(F̄x1, F̄z1)`.
    ///
    /// Within a group (arm or hand) every element shares the rotation matrices
    /// at a time point, so the element loop only accumulates `Σ F_x4`, `Σ F_z4`,
    /// `Σ λ F_x4` and `Σ λ F_z4` (`λ = r` on the arm, `r − w` on the hand); the
    /// force in stroke-plane axes (eq 49) follows per time point from those
    /// sums, and the torque `Σ p2 × F2` (eq 48) and spanwise force once the
    /// iteration has converged ([`finish_loads`](Self::finish_loads)).
    fn blade_pass(&self, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2] {
        self.vectorised_pass::<ReferencePass>(ws, v, variant)
    }

    /// Run pass `B` at induced velocity `v` in both builds of
    /// [`kernel::dispatch`].
    pub(super) fn vectorised_pass<B: PassBody>(
        &self,
        ws: &mut Workspace,
        v: [f64; 2],
        variant: Variant,
    ) -> [f64; 2] {
        struct Pass<'a, B> {
            model: &'a WingModel,
            ws: &'a mut Workspace,
            v: [f64; 2],
            variant: Variant,
            body: std::marker::PhantomData<B>,
        }
        impl<B: PassBody> kernel::Vectorised for Pass<'_, B> {
            type Output = [f64; 2];
            #[inline(always)]
            fn run(self) -> [f64; 2] {
                B::run(self.model, self.ws, self.v, self.variant)
            }
        }
        kernel::dispatch(Pass {
            model: self,
            ws,
            v,
            variant,
            body: std::marker::PhantomData::<B>,
        })
    }

    /// [`blade_pass`](Self::blade_pass), inlined into both builds of
    /// [`kernel::dispatch`].
    #[inline(always)]
    fn blade_pass_body(&self, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2] {
        let n_j = self.elements.len();
        let added_mass = variant.has_added_mass();
        Self::set_induced_velocity(ws, v);
        let Workspace {
            beat,
            groups,
            element_loads,
            loads,
            ..
        } = ws;
        // A group without elements (hand ratio 0 or 1) has zero loads; the
        // first element of a group sets its sums.
        let arm_count = self.elements.arm_count;
        for (field, empty) in groups.iter_mut().zip([arm_count == 0, arm_count == n_j]) {
            if empty {
                field.sums.iter_mut().for_each(|s| s.fill(0.0));
            }
        }
        let section = self.section.abc();
        let half_inv_dt = if beat.dt > 0.0 { 0.5 / beat.dt } else { 0.0 };
        for j in 0..n_j {
            let (hand, lever) = self.lever(j);
            let GroupField {
                velocity,
                per_lever,
                sums,
                ..
            } = &mut groups[usize::from(hand)];
            let [fx, fz, rfx, rfz] = sums;
            kernel::accumulate_body(
                &kernel::ElementConstants {
                    chord_m: self.elements.chord_m[j],
                    lever_m: lever,
                    air_density: self.bird.air_density_kg_m3,
                    half_inv_dt,
                    added_mass,
                    section,
                },
                &kernel::GroupVelocity {
                    offset: [&velocity[0], &velocity[1], &velocity[2]],
                    per_lever: [&per_lever[0], &per_lever[1], &per_lever[2]],
                    area_per_chord: &beat.area_per_chord,
                },
                &mut kernel::GroupSums {
                    fx,
                    fz,
                    rfx,
                    rfz,
                    first: j == 0 || j == arm_count,
                },
                element_loads,
            );
        }
        Self::stroke_plane_force(beat, groups, loads)
    }

    /// The per-time-point force on one wing in stroke-plane axes from the
    /// group sums (eq 49), into `loads.force1`, and its mean `(F̄x1, F̄z1)`.
    #[inline(always)]
    pub(super) fn stroke_plane_force(
        beat: &Beat,
        groups: &[GroupField; 2],
        loads: &mut Loads,
    ) -> [f64; 2] {
        let n_t = beat.len();
        // Stroke-plane axes: F1 = (R_σ R_θ R_φ)ᵀ F4 with F4 = (fx, 0, fz), both groups.
        let [arm, hand] = groups;
        let (a_fx, a_fz) = (&arm.sums[0][..n_t], &arm.sums[1][..n_t]);
        let (h_fx, h_fz) = (&hand.sums[0][..n_t], &hand.sums[1][..n_t]);
        for (axis, force) in loads.force1.iter_mut().enumerate() {
            let (ma, mh) = (&beat.to_blade[0], &beat.to_blade[1]);
            let (a0, a2) = (&ma.entry(0, axis)[..n_t], &ma.entry(2, axis)[..n_t]);
            let (h0, h2) = (&mh.entry(0, axis)[..n_t], &mh.entry(2, axis)[..n_t]);
            let force = &mut force[..n_t];
            for n in 0..n_t {
                force[n] =
                    (a_fx[n] * a0[n] + a_fz[n] * a2[n]) + (h_fx[n] * h0[n] + h_fz[n] * h2[n]);
            }
        }
        // Means of x1 and z1 (two independent running sums in one loop).
        let (fx1, fz1) = (&loads.force1[0][..n_t], &loads.force1[2][..n_t]);
        let (mut sx, mut sz) = (0.0, 0.0);
        for n in 0..n_t {
            sx += fx1[n];
            sz += fz1[n];
        }
        [sx / n_t as f64, sz / n_t as f64]
    }

    /// Per-time-point torque about x2 (eq 48) and spanwise force from the
    /// group sums of the last pass (zero without aerodynamics).
    fn finish_loads(&self, ws: &mut Workspace, aerodynamics: bool) {
        let n_t = ws.beat.len();
        let Workspace {
            beat,
            groups,
            loads,
            ..
        } = ws;
        for v in [&mut loads.torque, &mut loads.force_y2] {
            v.resize(n_t, 0.0);
        }
        if !aerodynamics {
            for v in loads
                .force1
                .iter_mut()
                .chain([&mut loads.torque, &mut loads.force_y2])
            {
                v.fill(0.0);
            }
            return;
        }
        // Group by group over the time points (loops that vectorise), the
        // same operations per time point as a sum starting from 0.
        let wrist = self.elements.wrist_m;
        let (torque, force_y2) = (&mut loads.torque[..n_t], &mut loads.force_y2[..n_t]);
        let e = &beat.extension[..n_t];
        for (g, field) in groups.iter().enumerate() {
            let [sfx, sfz, srfx, srfz] = field.sums.each_ref().map(|s| &s[..n_t]);
            // Elevation axes: F2 = Nᵀ F4, N = R_θ (arm) or R_σ R_θ (hand).
            let b = |row: usize, col: usize| &beat.elevation_to_blade[g].entry(row, col)[..n_t];
            let (b01, b21, b02, b22) = (b(0, 1), b(2, 1), b(0, 2), b(2, 2));
            if g == 0 {
                // Arm: p2 = (0, e r, 0).
                for n in 0..n_t {
                    force_y2[n] = 0.0 + (sfx[n] * b01[n] + sfz[n] * b21[n]);
                    torque[n] = 0.0 + e[n] * (srfx[n] * b02[n] + srfz[n] * b22[n]);
                }
                continue;
            }
            // Hand: p2 = (z3 sin θ, y3, z3 cos θ), y3 = e(λ cos σ + w), z3 = e λ sin σ.
            let (cs, ss) = (&beat.cos_sigma[..n_t], &beat.sin_sigma[..n_t]);
            let ct = &beat.cos_pronation[..n_t];
            for n in 0..n_t {
                force_y2[n] += sfx[n] * b01[n] + sfz[n] * b21[n];
                let r_f2z = srfx[n] * b02[n] + srfz[n] * b22[n];
                let f2z = sfx[n] * b02[n] + sfz[n] * b22[n];
                let r_f2y = srfx[n] * b01[n] + srfz[n] * b21[n];
                torque[n] +=
                    e[n] * cs[n] * r_f2z + e[n] * wrist * f2z - ct[n] * e[n] * ss[n] * r_f2y;
            }
        }
    }

    /// Angle of attack (eq 46) and local speed of every element at induced
    /// velocity `v`, for the histories.
    fn record_elements(&self, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> ElementRecord {
        let n_t = ws.beat.len();
        let n_j = self.elements.len();
        let mut record = ElementRecord {
            alpha_rad: vec![0.0; n_t * n_j],
            speed_ms: vec![0.0; n_t * n_j],
        };
        if !variant.has_aerodynamics() {
            return record;
        }
        Self::set_induced_velocity(ws, v);
        for j in 0..n_j {
            let (hand, lever) = self.lever(j);
            let field = &ws.groups[usize::from(hand)];
            for n in 0..n_t {
                let [ux, uy, uz] =
                    [0, 1, 2].map(|a| field.velocity[a][n] + lever * field.per_lever[a][n]);
                record.alpha_rad[n * n_j + j] = f64::atan2(-uz, ux);
                record.speed_ms[n * n_j + j] = (ux * ux + uy * uy + uz * uz).sqrt();
            }
        }
        record
    }
}

/// A blade-element pass: group sums and `loads.force1` at induced velocity
/// `v`, returning `(F̄x1, F̄z1)`; `run` must be `#[inline(always)]` (see
/// [`kernel::Vectorised`]).
pub(super) trait PassBody {
    /// Run the pass.
    fn run(model: &WingModel, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2];
}

/// [`WingModel::blade_pass_body`].
pub(super) struct ReferencePass;

impl PassBody for ReferencePass {
    #[inline(always)]
    fn run(model: &WingModel, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2] {
        model.blade_pass_body(ws, v, variant)
    }
}

fn trivially_converged() -> Convergence {
    Convergence {
        converged: true,
        passes: 1,
        residual_ms: 0.0,
    }
}
