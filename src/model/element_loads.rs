//! The default blade-element kernel ([`Kernel::Fast`](super::Kernel::Fast)):
//! one element's loads over one wingbeat, added to its group's sums, and
//! for the exact gradient (`model/gradient.rs`) the element's local Jacobian.
//!
//! Same physics as the reference kernel ([`kernel`](super::kernel), eqs
//! 27–35, 39, 46), with the quasi-steady loads multiplied out so that no
//! trigonometric quantity is formed. With `u4 = (x, y, z)`, `r² = x² + z²`,
//! `U² = r² + y²`, `cos α = x/r`, `sin α = −z/r`, `s² = sin² α = z²/r²` and
//! `w = q/r = ½ ρ c e Δr U²/r`, eqs 27–33 (`c_l = A sin 2α`,
//! `c_d = B + C cos 2α = B + C(1 − 2s²)`) become
//!
//! ```text
//! F_x4 = w x (K₁ s² − K₃),   F_z4 = w z (K₁ s² − K₂),
//! K₁ = 2A + 2C,   K₂ = 2A + B + C,   K₃ = B + C
//! ```
//!
//! (about 25 flops per element and time point; `1/r` from
//! [`inverse_sqrt`](quasi_steady::inverse_sqrt), without a double-precision
//! division). Added mass (eqs 34–35) with the unwrapped turn
//! `δ = α_{n−1} − α_{n+1}` of the in-plane velocity (the kernel doc of
//! [`kernel`](super::kernel)): with `m_h = (π/4) ρ c² e Δr / (2Δt)`,
//!
//! ```text
//! F_x4 −= m_h z_n δ_n,    F_z4 −= m_h (z_{n+1} − z_{n−1}).
//! ```
//!
//! `δ = asin(sin δ)` with `sin δ = (u_{n−1} × u_{n+1}) / (r_{n−1} r_{n+1})`
//! for `cos δ > 0`, by the odd Taylor series of `asin` truncated where its
//! remainder is below half an ulp: the degree is chosen per element from
//! the largest `|sin δ|` over the beat (degree 9 for `|sin δ| ≤ 0.0346`, up to
//! degree 27 for `|sin δ| ≤ 0.3159`, ~17° between neighbouring time points).
//! Turns beyond that take the library `atan2`: about 1 % of the points of
//! the optimiser's 8 × 64 search evaluations, against 8 % beyond the
//! reference kernel's fixed range of `|tan δ| < 1/8`; none at 400 time points.
//!
//! Differences from the reference kernel are rounding only: the formulas are
//! algebraically identical, so the loads agree to a few ulps per element and
//! time point, and an evaluation's means to ~1e-14 relative
//! (`tests/kernel_agreement.rs`). The loops are branch-free over the time
//! points and compiled for the baseline target and for AVX2 + FMA
//! ([`dispatch`](super::kernel::dispatch)). Products that are added use
//! `f64::mul_add`, the IEEE fused multiply-add, correctly rounded on every
//! target (the FMA instruction, or the C library's `fma` where the CPU has
//! none: much slower, same bits), so both builds still give bit-identical
//! results, as does any thread count.
//!
//! # Local Jacobian
//!
//! [`add_jacobian`] differentiates the element's loads at time point `n`
//! with respect to its blade-axis velocity at `n` and, through added mass,
//! at `n ± 1`; with `t = 1/r²`, `c² = x² t`, `ω = w/U²`,
//! `p_x = ω x (K₁s² − K₃) = F_x,qs/U²`, `p_z = ω z (K₁s² − K₂)` and
//! `m = 2wK₁t` (quasi-steady `F`s on the right),
//!
//! ```text
//! ∂F_x/∂x = x (2p_x − t F_x) + w (K₁s² − K₃) − m x² s²
//! ∂F_x/∂y = 2 y p_x
//! ∂F_x/∂z = z (2p_x − t F_x) + m x z c² − m_h δ_n
//! ∂F_z/∂x = x (2p_z − t F_z) − m x z s²
//! ∂F_z/∂y = 2 y p_z
//! ∂F_z/∂z = z (2p_z − t F_z) + w (K₁s² − K₂) + m z² c²
//! ∂F_x/∂(x, z)_{n±1} = ∓ m_h z_n (−z t, x t)_{n±1},   ∂F_z/∂z_{n±1} = ∓ m_h
//! ```
//!
//! (the in-plane angle `β = atan2(z, x) = −α` has gradient `(−z t, x t)`,
//! and `δ = β_{n+1} − β_{n−1}`). The entries are summed over a group's
//! elements weighted by `λ⁰, λ¹, λ²` ([`JacobianSums`]): a group's
//! velocities are `V(t) + λ P(t)`, so the derivatives of its sums `ΣF_4`
//! and `ΣλF_4` along any change of `V` and `P` follow per time point from
//! these sums, and the constant `∓m_h` entries from `Σ λᵏ c²`.
//!
//! This file holds what a pass hands the kernel, the element's scratch and
//! [`accumulate`], the loads of one element; its parts are the quasi-steady
//! loads (`model/element_loads/quasi_steady.rs`), added mass and the turn's
//! series (`model/element_loads/added_mass.rs`) and the local Jacobian
//! (`model/element_loads/jacobian.rs`).

use super::kernel::{ElementConstants, GroupSums, GroupVelocity};

mod added_mass;
mod jacobian;
mod quasi_steady;

use added_mass::added_mass;
pub(super) use jacobian::{add_jacobian, JacobianSums};
use quasi_steady::quasi_steady;

/// Section constants `K₁, K₂, K₃` of the multiplied-out eqs 27–33 from `A, B, C`.
pub(super) fn multiplied_out(section: [f64; 3]) -> [f64; 3] {
    let [a, b, c] = section;
    [2.0 * a + 2.0 * c, 2.0 * a + b + c, b + c]
}

/// Per-time-point factors shared by every element of a pass.
pub(super) struct TimeFactors<'a> {
    /// `½ ρ e Δr` (multiply by the chord for `½ ρ s`).
    pub(super) half_rho_area: &'a [f64],
    /// `(π/4) ρ e Δr / (2Δt)` (multiply by `c²` for `m_h`); zero without added mass.
    pub(super) added_mass_rate: &'a [f64],
}

/// One element's scratch over the beat; see [`ElementScratch::resize`].
#[derive(Debug, Default)]
pub(super) struct ElementScratch {
    /// `x`, `z` and `1/r` with one periodic halo point at each end (index
    /// `n + 1` holds time point `n`).
    xs: Vec<f64>,
    zs: Vec<f64>,
    inv_rs: Vec<f64>,
    /// Quasi-steady `F_x4`, `F_z4`.
    fx: Vec<f64>,
    fz: Vec<f64>,
    /// `sin δ`, or 2 where `cos δ ≤ 0` (outside every series).
    sines: Vec<f64>,
    /// The turn `δ` (for [`add_jacobian`]).
    turns: Vec<f64>,
}

impl ElementScratch {
    /// The halo arrays of `x`, `z` and `1/r` the last pass left.
    pub(super) fn halo(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.xs, &self.zs, &self.inv_rs)
    }

    /// The quasi-steady `F_x4`, `F_z4` and the `sin δ` (or 2) the last pass left.
    pub(super) fn loads_and_sines(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.fx, &self.fz, &self.sines)
    }

    /// Make room for `n_t` time points.
    pub(super) fn resize(&mut self, n_t: usize) {
        for v in [&mut self.xs, &mut self.zs, &mut self.inv_rs] {
            v.resize(n_t + 2, 0.0);
        }
        for v in [&mut self.fx, &mut self.fz, &mut self.sines, &mut self.turns] {
            v.resize(n_t, 0.0);
        }
    }
}

/// Add one element's blade-axis loads over the beat to its group's sums
/// (which the caller zeroed before the first element).
#[inline(always)]
pub(super) fn accumulate(
    k: &ElementConstants,
    u: &GroupVelocity,
    time: &TimeFactors,
    sums: &mut GroupSums,
    scratch: &mut ElementScratch,
) {
    let n_t = u.area_per_chord.len();
    quasi_steady(k, u, time, scratch);
    if k.added_mass {
        added_mass(k, time, sums, scratch);
    } else {
        add_to_sums(k.lever_m, &scratch.fx[..n_t], &scratch.fz[..n_t], sums);
    }
}

/// Add loads without added mass to the sums.
#[inline(always)]
fn add_to_sums(lever: f64, fx: &[f64], fz: &[f64], sums: &mut GroupSums) {
    let n_t = fx.len();
    let (sfx, sfz) = (&mut sums.fx[..n_t], &mut sums.fz[..n_t]);
    let (srfx, srfz) = (&mut sums.rfx[..n_t], &mut sums.rfz[..n_t]);
    for n in 0..n_t {
        sfx[n] += fx[n];
        sfz[n] += fz[n];
        srfx[n] = lever.mul_add(fx[n], srfx[n]);
        srfz[n] = lever.mul_add(fz[n], srfz[n]);
    }
}
