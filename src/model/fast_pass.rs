//! Step 4 with the default kernel ([`Kernel::Fast`]): one blade-element pass
//! over every element ([`element_loads`](super::element_loads)), summed per
//! group and turned into the force on one wing in stroke-plane axes (eq 49)
//! exactly as the reference pass does.

use super::element_loads::{self, ElementScratch, JacobianSums, TimeFactors};
use super::evaluate::{PassBody, WingModel};
use super::induced_jacobian::{self, InducedDirections, InducedSums};
use super::kernel::{ElementConstants, GroupSums, GroupVelocity};
use super::variant::Variant;
use super::workspace::Workspace;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Which blade-element kernel an evaluation uses (both run the same
/// momentum iteration, `model/momentum.rs`; they agree to ≤ 1e-14
/// relative, `tests/kernel_agreement.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Kernel {
    /// The multiplied-out loads of `model/element_loads.rs`.
    #[default]
    Fast,
    /// The kernel before issue 16 (`model/kernel.rs`), kept to measure the
    /// default against (`--set search.kernel=reference`).
    Reference,
}

impl Kernel {
    /// Both kernels, for help texts.
    pub const ALL: [Kernel; 2] = [Kernel::Fast, Kernel::Reference];

    /// `fast` or `reference` (`--set search.kernel`).
    pub fn name(&self) -> &'static str {
        match self {
            Kernel::Fast => "fast",
            Kernel::Reference => "reference",
        }
    }
}

crate::model::named::parse_by_name!(Kernel, "blade-element kernel", name);

/// Scratch of the fast pass.
#[derive(Debug, Default)]
pub(super) struct FastScratch {
    element: ElementScratch,
    /// [`TimeFactors`] storage.
    half_rho_area: Vec<f64>,
    pub(super) added_mass_rate: Vec<f64>,
    /// Arm and hand sums of the local Jacobian (the derivative pass only).
    pub(super) jacobian: [JacobianSums; 2],
    /// Arm and hand sums of `∂F4/∂v` (the Newton pass only).
    induced: [InducedSums; 2],
}

impl WingModel {
    /// One pass of the fast kernel at induced velocity `v = (v_x1, v_z1)`:
    /// the group sums, `loads.force1`, and the mean force on one wing
    /// `(F̄x1, F̄z1)`.
    pub(super) fn fast_pass(&self, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2] {
        self.vectorised_pass::<FastPass>(ws, v, variant)
    }

    /// [`fast_pass`](Self::fast_pass) that also sums the local Jacobian
    /// into `ws.fast.jacobian` (for `model/gradient.rs`).
    pub(super) fn derivative_pass(
        &self,
        ws: &mut Workspace,
        v: [f64; 2],
        variant: Variant,
    ) -> [f64; 2] {
        self.vectorised_pass::<DerivativePass>(ws, v, variant)
    }

    /// [`fast_pass`](Self::fast_pass) that also returns `∂F̄1/∂v`, the
    /// Jacobian of the mean force on one wing `(F̄x1, F̄z1)` with respect to
    /// `v = (v_x1, v_z1)` (row-major; `model/induced_jacobian.rs`), for the
    /// Newton start of the momentum iteration.
    pub(super) fn newton_pass(
        &self,
        ws: &mut Workspace,
        v: [f64; 2],
        variant: Variant,
    ) -> ([f64; 2], [f64; 4]) {
        let force = self.vectorised_pass::<NewtonPass>(ws, v, variant);
        (force, Self::induced_jacobian(ws))
    }

    /// `∂F̄1/∂v` from the group sums of `∂F4/∂v` of the last Newton pass:
    /// `F1 = (R_σ R_θ R_φ)ᵀ F4` per time point (eq 49), averaged.
    fn induced_jacobian(ws: &Workspace) -> [f64; 4] {
        let n_t = ws.beat.len();
        let mut jacobian = [0.0; 4];
        for (to_blade, induced) in ws.beat.to_blade.iter().zip(&ws.fast.induced) {
            let [sx_x, sz_x, sx_z, sz_z] = induced.sums.each_ref().map(|s| &s[..n_t]);
            for (row, axis) in [0, 2].into_iter().enumerate() {
                let (m0, m2) = (
                    &to_blade.entry(0, axis)[..n_t],
                    &to_blade.entry(2, axis)[..n_t],
                );
                let (mut by_x, mut by_z) = (0.0, 0.0);
                for n in 0..n_t {
                    by_x += m0[n] * sx_x[n] + m2[n] * sz_x[n];
                    by_z += m0[n] * sx_z[n] + m2[n] * sz_z[n];
                }
                jacobian[2 * row] += by_x / n_t as f64;
                jacobian[2 * row + 1] += by_z / n_t as f64;
            }
        }
        jacobian
    }

    /// One fast pass; `JACOBIAN` also sums the local Jacobian (the
    /// gradient's derivative pass), `INDUCED` the sums of `∂F4/∂v` (the
    /// Newton pass).
    #[inline(always)]
    fn fast_pass_body<const JACOBIAN: bool, const INDUCED: bool>(
        &self,
        ws: &mut Workspace,
        v: [f64; 2],
        variant: Variant,
    ) -> [f64; 2] {
        let n_t = self.resolution.timesteps;
        let added_mass = variant.has_added_mass();
        Self::set_induced_velocity(ws, v);
        let Workspace {
            beat,
            groups,
            loads,
            fast,
            ..
        } = ws;
        let FastScratch {
            element,
            half_rho_area,
            added_mass_rate,
            jacobian,
            induced,
        } = fast;
        element.resize(n_t);
        let rho = self.bird.air_density_kg_m3;
        let half_inv_dt = if beat.dt > 0.0 && added_mass {
            0.5 / beat.dt
        } else {
            0.0
        };
        half_rho_area.clear();
        half_rho_area.extend(beat.area_per_chord.iter().map(|a| 0.5 * rho * a));
        added_mass_rate.clear();
        added_mass_rate.extend(
            beat.area_per_chord
                .iter()
                .map(|a| 0.25 * std::f64::consts::PI * rho * a * half_inv_dt),
        );
        let time = TimeFactors {
            half_rho_area,
            added_mass_rate,
        };
        for ((field, jacobian), induced) in groups
            .iter_mut()
            .zip(jacobian.iter_mut())
            .zip(induced.iter_mut())
        {
            field.sums.iter_mut().for_each(|s| s.fill(0.0));
            if JACOBIAN {
                jacobian.reset(n_t);
            }
            if INDUCED {
                induced.reset(n_t);
            }
        }
        let directions = |g: usize| {
            let m = &beat.to_blade[g];
            InducedDirections {
                along: [0, 2].map(|col| [0, 1, 2].map(|row| &m.entry(row, col)[..n_t])),
            }
        };
        let section = self.section.abc();
        for j in 0..self.elements.len() {
            let (hand, lever) = self.lever(j);
            let field = &mut groups[usize::from(hand)];
            let [fx, fz, rfx, rfz] = &mut field.sums;
            let constants = ElementConstants {
                chord_m: self.elements.chord_m[j],
                lever_m: lever,
                air_density: rho,
                half_inv_dt,
                added_mass,
                section,
            };
            let velocity = GroupVelocity {
                offset: field.velocity.each_ref().map(|v| &v[..]),
                per_lever: field.per_lever.each_ref().map(|v| &v[..]),
                area_per_chord: &beat.area_per_chord,
            };
            element_loads::accumulate(
                &constants,
                &velocity,
                &time,
                &mut GroupSums {
                    fx,
                    fz,
                    rfx,
                    rfz,
                    first: false,
                },
                element,
            );
            if JACOBIAN {
                element_loads::add_jacobian(
                    &constants,
                    &velocity,
                    &time,
                    element,
                    &mut jacobian[usize::from(hand)],
                );
            }
            if INDUCED {
                induced_jacobian::add_element(
                    &constants,
                    &velocity,
                    &time,
                    &directions(usize::from(hand)),
                    element,
                    &mut induced[usize::from(hand)],
                );
            }
        }
        if INDUCED {
            for (g, induced) in induced.iter_mut().enumerate() {
                induced_jacobian::finish_group(&time, &directions(g), induced);
            }
        }
        Self::stroke_plane_force(beat, groups, loads)
    }
}

/// [`WingModel::fast_pass_body`].
struct FastPass;

impl PassBody for FastPass {
    #[inline(always)]
    fn run(model: &WingModel, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2] {
        model.fast_pass_body::<false, false>(ws, v, variant)
    }
}

/// [`WingModel::fast_pass_body`] with the sums of `∂F4/∂v`.
struct NewtonPass;

impl PassBody for NewtonPass {
    #[inline(always)]
    fn run(model: &WingModel, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2] {
        model.fast_pass_body::<false, true>(ws, v, variant)
    }
}

/// [`WingModel::fast_pass_body`] with the local Jacobian.
struct DerivativePass;

impl PassBody for DerivativePass {
    #[inline(always)]
    fn run(model: &WingModel, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2] {
        model.fast_pass_body::<true, false>(ws, v, variant)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::evaluate::EvalOptions;
    use crate::model::kernel::Vectorised;
    use crate::model::{Bird, FlightCondition, Kinematics, Resolution};

    /// One pass of `B` in whichever build `run` selects.
    struct OnePass<'a, B> {
        model: &'a WingModel,
        ws: &'a mut Workspace,
        variant: Variant,
        body: std::marker::PhantomData<B>,
    }

    impl<B: PassBody> Vectorised for OnePass<'_, B> {
        type Output = Vec<u64>;
        #[inline(always)]
        fn run(self) -> Vec<u64> {
            let f = B::run(self.model, self.ws, [0.2, 0.6], self.variant);
            let sums = self.ws.groups.iter().flat_map(|g| g.sums.iter().flatten());
            f.iter().chain(sums).map(|x| x.to_bits()).collect()
        }
    }

    fn every_build<B: PassBody>(
        model: &WingModel,
        ws: &mut Workspace,
        variant: Variant,
    ) -> Vec<Vec<u64>> {
        fn task<'a, B>(
            model: &'a WingModel,
            ws: &'a mut Workspace,
            variant: Variant,
        ) -> OnePass<'a, B> {
            OnePass {
                model,
                ws,
                variant,
                body: std::marker::PhantomData,
            }
        }
        // The body called directly: this test function has no target features.
        let mut bits = vec![task::<B>(model, ws, variant).run()];
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::is_x86_feature_detected as has;
            if has!("avx2") && has!("fma") {
                // SAFETY: the CPU has the features.
                bits.push(unsafe { crate::model::kernel::run_avx2(task::<B>(model, ws, variant)) });
            }
        }
        bits
    }

    /// A hover beat whose turns leave the added-mass series.
    fn hover() -> Kinematics {
        Kinematics {
            frequency_hz: 8.0,
            elevation_deg: 75.0,
            pronation_deg: 60.0,
            stroke_plane_deg: -90.0,
            extension: 1.0,
            ..Kinematics::TABLE_4
        }
    }

    #[test]
    fn every_build_gives_the_same_bits() {
        // Table 4 at both of the optimiser's resolutions, with and without
        // added mass, and a hover beat whose turns leave the series.
        let hover = hover();
        for (kin, speed) in [(Kinematics::TABLE_4, 12.1), (hover, 0.0)] {
            for (elements, timesteps) in [(32, 400), (8, 64)] {
                let model = WingModel::new(
                    &Bird::pigeon(),
                    Resolution {
                        elements,
                        timesteps,
                    },
                )
                .unwrap();
                for variant in [Variant::Full, Variant::NoAddedMass] {
                    let mut ws = Workspace::new();
                    let options = EvalOptions {
                        variant,
                        ..EvalOptions::default()
                    };
                    model
                        .evaluate_with(&kin, &FlightCondition::level(speed), &options, &mut ws)
                        .unwrap();
                    for bits in [
                        every_build::<FastPass>(&model, &mut ws, variant),
                        every_build::<DerivativePass>(&model, &mut ws, variant),
                        every_build::<NewtonPass>(&model, &mut ws, variant),
                        every_build::<crate::model::evaluate::ReferencePass>(
                            &model, &mut ws, variant,
                        ),
                    ] {
                        assert!(
                            bits.windows(2).all(|w| w[0] == w[1]),
                            "{elements} x {timesteps} {variant}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn newton_pass_gives_the_fast_pass_force() {
        let model = WingModel::new(&Bird::pigeon(), Resolution::default()).unwrap();
        let mut ws = Workspace::new();
        let kin = Kinematics::TABLE_4;
        model
            .evaluate_with(
                &kin,
                &FlightCondition::level(12.1),
                &EvalOptions::default(),
                &mut ws,
            )
            .unwrap();
        let v = [0.3, 1.1];
        let plain = model.fast_pass(&mut ws, v, Variant::Full);
        let (newton, _) = model.newton_pass(&mut ws, v, Variant::Full);
        assert_eq!(plain.map(f64::to_bits), newton.map(f64::to_bits));
    }

    #[test]
    fn induced_jacobian_matches_differences() {
        // ∂F̄1/∂v against central differences of the pass (h = 1e-5 m/s,
        // truncation ~h² F‴ ≈ 1e-10 N per m/s), with and without added
        // mass, in cruise and in hover. The only approximation is the turn
        // δ ≈ sin δ in one added-mass term (induced_jacobian's module doc).
        let hover = hover();
        for (kin, speed) in [(Kinematics::TABLE_4, 12.1), (hover, 0.0)] {
            for (elements, timesteps) in [(32, 400), (8, 64)] {
                let resolution = Resolution {
                    elements,
                    timesteps,
                };
                let model = WingModel::new(&Bird::pigeon(), resolution).unwrap();
                for variant in [Variant::Full, Variant::NoAddedMass] {
                    let mut ws = Workspace::new();
                    let options = EvalOptions {
                        variant,
                        ..EvalOptions::default()
                    };
                    let cond = FlightCondition::level(speed);
                    let eval = model.evaluate_with(&kin, &cond, &options, &mut ws).unwrap();
                    let v = eval.induced_velocity_ms;
                    let (_, exact) = model.newton_pass(&mut ws, v, variant);
                    let h = 1e-5;
                    let scale = exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    for k in 0..2 {
                        let mut ahead = v;
                        ahead[k] += h;
                        let mut behind = v;
                        behind[k] -= h;
                        let fa = model.fast_pass(&mut ws, ahead, variant);
                        let fb = model.fast_pass(&mut ws, behind, variant);
                        for row in 0..2 {
                            let difference = (fa[row] - fb[row]) / (2.0 * h);
                            let got = exact[2 * row + k];
                            assert!(
                                (got - difference).abs() <= 2e-4 * scale,
                                "{elements} x {timesteps} {variant} V = {speed}: ∂F{row}/∂v{k} {got} vs {difference}"
                            );
                        }
                    }
                }
            }
        }
    }
}
