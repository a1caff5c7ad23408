//! The blade-element ↔ momentum iteration of one evaluation (Fig 17, step 4
//! of [`super`]): what it solves for, where it starts (a nearby
//! evaluation's end, or the induced velocity of the balance force) and
//! which solver runs it for the model's kernel and momentum method.

use super::{WingModel, MAX_MOMENTUM_PASSES};
use crate::model::fast_pass::Kernel;
use crate::model::kinematics::{FlightCondition, Kinematics};
use crate::model::momentum::{
    induced_velocity, momentum_map_jacobian, solve_fixed_point, solve_from, solve_near,
    Convergence, FirstPass, MomentumMethod, MomentumStart,
};
use crate::model::variant::Variant;
use crate::model::workspace::Workspace;

/// What the momentum iteration of one evaluation solves for: the wingbeat
/// and condition (whose beat is in the workspace), the physics, the disk
/// area and the tolerance `|Δv_i|` (m/s).
#[derive(Clone, Copy)]
pub(super) struct MomentumProblem<'a> {
    pub(super) kinematics: &'a Kinematics,
    pub(super) condition: &'a FlightCondition,
    pub(super) variant: Variant,
    pub(super) disk_area: f64,
    pub(super) tolerance: f64,
}

impl WingModel {
    /// The blade-element ↔ momentum iteration (Fig 17) of `problem`, from
    /// `start` if given ([`solve_near`]), otherwise from the balance guess
    /// by [`Self::momentum`]'s method.
    pub(super) fn solve_momentum(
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
}

pub(super) fn trivially_converged() -> Convergence {
    Convergence {
        converged: true,
        passes: 1,
        residual_ms: 0.0,
    }
}
