//! Step 2 of the exact gradient ([`super`]): the group sums `ΣF_4`, `ΣλF_4`
//! per group and time point in dual numbers, from the local Jacobian the
//! derivative pass summed (`model/element_loads.rs`), `d(ΣF) = E⁰ dV + E¹ dP`,
//! plus the loads' own dependence on `e Δr` and `1/2Δt`.

use super::{three, Pose, D, N};
use crate::model::element_loads::JacobianSums;
use crate::model::evaluate::WingModel;
use crate::model::variant::Variant;
use crate::model::workspace::Workspace;

impl WingModel {
    /// Step 2: the group sums `ΣF_x4, ΣF_z4, ΣλF_x4, ΣλF_z4` per group and
    /// time point, in dual numbers (module doc).
    pub(super) fn dual_sums(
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
        let velocities = zero_lever_velocities(poses, induced);
        let velocity = |n: usize, g: usize| -> [D; 3] { velocities[n][g] };
        let rate = &ws.fast.added_mass_rate;
        let chord_moments = self.chord_moments(variant);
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

    /// `Σ_j λ_jᵏ c_j²` per group, `k ≤ 2` (the constant `∓m_h` entries of the
    /// module doc of `model/element_loads.rs`); zero without added mass.
    fn chord_moments(&self, variant: Variant) -> [[f64; 3]; 2] {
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
        chord_moments
    }
}

/// Velocity at zero lever including `v_i` (eqs 43–44), per time point and
/// group.
fn zero_lever_velocities(poses: &[Pose], induced: [D; 2]) -> Vec<[[D; 3]; 2]> {
    poses
        .iter()
        .map(|p| {
            let group = |g: usize| {
                let m = &p.to_blade[g];
                three(|a| p.offset[g][a] + m[a][0] * induced[0] + m[a][2] * induced[1])
            };
            [group(0), group(1)]
        })
        .collect()
}
