//! The reference blade-element pass ([`Kernel::Reference`](crate::model::Kernel),
//! step 4 of [`super`]) and what every pass shares: the element levers, the
//! induced velocity set into the group fields, the dispatch into both builds
//! of [`kernel::dispatch`] ([`PassBody`]) and the stroke-plane force from the
//! group sums (eq 49).

use super::WingModel;
use crate::model::beat::{Beat, GroupField};
use crate::model::kernel;
use crate::model::variant::Variant;
use crate::model::workspace::{Loads, Workspace};

impl WingModel {
    /// Whether element `j` is on the hand, and its lever `λ` (`r` on the arm,
    /// `r − w` on the hand).
    #[inline(always)]
    pub(in crate::model) fn lever(&self, j: usize) -> (bool, f64) {
        let hand = self.elements.is_hand(j);
        let r = self.elements.span_m[j];
        (hand, if hand { r - self.elements.wrist_m } else { r })
    }

    /// Set the groups' velocity at zero lever to `offset + M v`, with `M`
    /// the stroke-plane → blade rotation and `v = (v_x1, 0, v_z1)` (eqs 43–44).
    #[inline(always)]
    pub(in crate::model) fn set_induced_velocity(ws: &mut Workspace, v: [f64; 2]) {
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
    pub(super) fn blade_pass(&self, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2] {
        self.vectorised_pass::<ReferencePass>(ws, v, variant)
    }

    /// Run pass `B` at induced velocity `v` in both builds of
    /// [`kernel::dispatch`].
    pub(in crate::model) fn vectorised_pass<B: PassBody>(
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
    pub(in crate::model) fn stroke_plane_force(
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
}

/// A blade-element pass: group sums and `loads.force1` at induced velocity
/// `v`, returning `(F̄x1, F̄z1)`; `run` must be `#[inline(always)]` (see
/// [`kernel::Vectorised`]).
pub(in crate::model) trait PassBody {
    /// Run the pass.
    fn run(model: &WingModel, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2];
}

/// [`WingModel::blade_pass_body`].
pub(in crate::model) struct ReferencePass;

impl PassBody for ReferencePass {
    #[inline(always)]
    fn run(model: &WingModel, ws: &mut Workspace, v: [f64; 2], variant: Variant) -> [f64; 2] {
        model.blade_pass_body(ws, v, variant)
    }
}
