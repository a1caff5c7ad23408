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
//! [`inverse_sqrt`], without a double-precision division). Added mass (eqs 34–35) with the unwrapped turn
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

use super::finite_difference::ASIN_TAYLOR;
use super::kernel::{ElementConstants, GroupSums, GroupVelocity};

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

/// Sums over a group's elements, per time point, of the local Jacobian
/// entries weighted by `λ⁰, λ¹, λ²` (`entries[k][e][n]`, the ten entries `e`
/// of the module doc in the order `∂F_x/∂(x, y, z)`, `∂F_z/∂(x, y, z)`,
/// `∂F_x/∂(x, z)_{n−1}`, `∂F_x/∂(x, z)_{n+1}`), and of the added-mass loads
/// `Σ F_x,am`, `Σ F_z,am`, `Σ λ F_x,am`, `Σ λ F_z,am`.
#[derive(Debug, Default)]
pub(super) struct JacobianSums {
    pub(super) entries: [[Vec<f64>; ENTRIES]; 3],
    pub(super) added_mass: [Vec<f64>; 4],
}

/// Number of accumulated local Jacobian entries.
pub(super) const ENTRIES: usize = 10;

impl JacobianSums {
    /// Zero every sum for `n_t` time points.
    pub(super) fn reset(&mut self, n_t: usize) {
        for v in self
            .entries
            .iter_mut()
            .flatten()
            .chain(&mut self.added_mass)
        {
            v.clear();
            v.resize(n_t, 0.0);
        }
    }
}

/// `(TERMS, largest |s|)`: the series of [`asin_series`] with `TERMS` terms
/// after `s` (degree `2 TERMS + 1`) is exact to rounding for `|s|` up to the
/// bound: its remainder, below `a_{TERMS+1} s^{2 TERMS + 2} / (1 − s²)`
/// relative, is under 2⁻⁵⁴.
const SERIES: [(usize, f64); 5] = [
    (4, 0.0346),
    (6, 0.0936),
    (8, 0.1614),
    (10, 0.2276),
    (13, 0.3159),
];

/// `asin s` by the series of `TERMS` terms after `s` (see [`SERIES`]), its
/// polynomial in `s²` split into even and odd coefficients (two short
/// Horner chains, so the loop is not latency-bound).
#[inline(always)]
fn asin_series<const TERMS: usize>(s: f64) -> f64 {
    let x = s * s;
    let x2 = x * x;
    // P(x) = Σ_{i<TERMS} a_{i+1} xⁱ = E(x²) + x O(x²).
    let mut even = 0.0f64;
    let mut odd = 0.0f64;
    let mut i = TERMS;
    while i > 0 {
        i -= 1;
        if i % 2 == 0 {
            even = even.mul_add(x2, ASIN_TAYLOR[i]);
        } else {
            odd = odd.mul_add(x2, ASIN_TAYLOR[i]);
        }
    }
    s.mul_add(x * x.mul_add(odd, even), s)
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

/// Eqs 27–33 multiplied out (module doc): velocity, `x`, `z`, `1/r` into the
/// halo arrays and the quasi-steady loads.
#[inline(always)]
fn quasi_steady(
    k: &ElementConstants,
    u: &GroupVelocity,
    time: &TimeFactors,
    scratch: &mut ElementScratch,
) {
    let n_t = u.area_per_chord.len();
    let lever = k.lever_m;
    let [k1, k2, k3] = multiplied_out(k.section);
    let [vx, vy, vz] = u.offset.map(|v| &v[..n_t]);
    let [px, py, pz] = u.per_lever.map(|v| &v[..n_t]);
    let half_rho_area = &time.half_rho_area[..n_t];
    let xs = &mut scratch.xs[1..=n_t];
    let zs = &mut scratch.zs[1..=n_t];
    let inv_rs = &mut scratch.inv_rs[1..=n_t];
    let (fx, fz) = (&mut scratch.fx[..n_t], &mut scratch.fz[..n_t]);
    for n in 0..n_t {
        let x = lever.mul_add(px[n], vx[n]);
        let y = lever.mul_add(py[n], vy[n]);
        let z = lever.mul_add(pz[n], vz[n]);
        let z2 = z * z;
        // A zero in-plane speed gives zero load (x = z = 0, w finite).
        let r2 = x.mul_add(x, z2);
        let inv_r = inverse_sqrt(r2);
        let t = inv_r * inv_r;
        let w = (k.chord_m * half_rho_area[n]) * y.mul_add(y, r2) * inv_r; // q / r
        let s2 = z2 * t;
        xs[n] = x;
        zs[n] = z;
        inv_rs[n] = inv_r;
        fx[n] = (w * x) * k1.mul_add(s2, -k3);
        fz[n] = (w * z) * k1.mul_add(s2, -k2);
    }
}

/// `1/√r²` to within an ulp or two, without a double-precision division or
/// square root (the kernel's bottleneck otherwise: they share one divider).
///
/// A single-precision seed `1/√r²` (`sqrt` and division in `f32` are
/// correctly rounded IEEE operations, so the seed is the same on every
/// machine; relative error below 2⁻²³) and two Newton steps
/// `y ← y (3/2 − ½ r² y²)`, each squaring the relative error:
/// 1.2e-7 → 2e-14 → 6e-28, below rounding. `r²` is clamped to
/// `[10⁻³⁰, 10³⁰]` for the seed (single precision's range); below 10⁻³⁰
/// (in-plane speed under 10⁻¹⁵ m/s, where the loads vanish with `x` and
/// `z`) the result is finite but not exact. `r² = 0` gives a finite value
/// too, so a zero in-plane velocity gives zero load.
#[inline(always)]
fn inverse_sqrt(r2: f64) -> f64 {
    let seed = 1.0f32 / (r2.clamp(1e-30, 1e30) as f32).sqrt();
    let mut y = f64::from(seed);
    for _ in 0..2 {
        let half_r2_y = 0.5 * r2 * y;
        y *= (-half_r2_y).mul_add(y, 1.5);
    }
    y
}

/// Eqs 34–35 and the group sums; see the module doc for the turn.
#[inline(always)]
fn added_mass(
    k: &ElementConstants,
    time: &TimeFactors,
    sums: &mut GroupSums,
    scratch: &mut ElementScratch,
) {
    let n_t = scratch.fx.len();
    for v in [&mut scratch.xs, &mut scratch.zs, &mut scratch.inv_rs] {
        (v[0], v[n_t + 1]) = (v[n_t], v[1]);
    }
    let ElementScratch {
        xs,
        zs,
        inv_rs,
        fx,
        fz,
        sines,
        ..
    } = scratch;
    let (xs, zs, inv_rs) = (&xs[..n_t + 2], &zs[..n_t + 2], &inv_rs[..n_t + 2]);
    let sines = &mut sines[..n_t];
    // sin δ at time point n (halo index n + 1) from its neighbours (n, n + 2).
    let mut largest_bits = 0i64;
    for n in 0..n_t {
        let (cross, dot) = cross_dot(xs, zs, n);
        let sine = cross * (inv_rs[n] * inv_rs[n + 2]);
        let sine = if dot > 0.0 { sine } else { 2.0 };
        sines[n] = sine;
        // Largest |sin δ| by its bits (monotonic for non-negative floats,
        // and NaN above everything, so a NaN is never hidden).
        largest_bits = largest_bits.max(sine.abs().to_bits() as i64);
    }
    let largest = f64::from_bits(largest_bits as u64);
    let loads = Loads {
        lever: k.lever_m,
        c2: k.chord_m * k.chord_m,
        rate: &time.added_mass_rate[..n_t],
        zs,
        fx: &fx[..n_t],
        fz: &fz[..n_t],
        sines,
    };
    let limit = match SERIES.iter().find(|(_, s)| largest <= *s) {
        Some(&(4, s)) => loads.add::<4>(s, sums),
        Some(&(6, s)) => loads.add::<6>(s, sums),
        Some(&(8, s)) => loads.add::<8>(s, sums),
        Some(&(10, s)) => loads.add::<10>(s, sums),
        _ => loads.add::<13>(SERIES[4].1, sums),
    };
    let all_inside = largest <= limit; // false for NaN
    if !all_inside {
        // Turns outside the series (or not finite): the library atan2. The
        // loop added these points with δ = 0.
        for n in 0..n_t {
            let inside = sines[n].abs() <= limit;
            if !inside {
                let (cross, dot) = cross_dot(xs, zs, n);
                let turn = cross.atan2(dot);
                let added = -(loads.c2 * loads.rate[n]) * zs[n + 1] * turn;
                sums.fx[n] += added;
                sums.rfx[n] = k.lever_m.mul_add(added, sums.rfx[n]);
            }
        }
    }
}

/// `(u_{n−1} × u_{n+1}, u_{n−1} · u_{n+1})` of the in-plane velocities
/// around time point `n` (halo indices `n`, `n + 2`).
#[inline(always)]
fn cross_dot(xs: &[f64], zs: &[f64], n: usize) -> (f64, f64) {
    let (xp, zp, xq, zq) = (xs[n], zs[n], xs[n + 2], zs[n + 2]);
    (xp.mul_add(zq, -(zp * xq)), xp.mul_add(xq, zp * zq))
}

/// What the added-mass loop reads.
struct Loads<'a> {
    lever: f64,
    /// `c²`.
    c2: f64,
    /// [`TimeFactors::added_mass_rate`].
    rate: &'a [f64],
    /// Halo array of `z`.
    zs: &'a [f64],
    /// Quasi-steady loads.
    fx: &'a [f64],
    fz: &'a [f64],
    /// `sin δ` (or 2).
    sines: &'a [f64],
}

impl Loads<'_> {
    /// Add the loads with added mass to the sums, `δ` by the series of
    /// `TERMS` terms where `|sin δ| ≤ limit` and 0 elsewhere; returns `limit`.
    #[inline(always)]
    fn add<const TERMS: usize>(&self, limit: f64, sums: &mut GroupSums) -> f64 {
        let n_t = self.fx.len();
        let (zs, rate, sines) = (&self.zs[..n_t + 2], &self.rate[..n_t], &self.sines[..n_t]);
        let (fx, fz) = (&self.fx[..n_t], &self.fz[..n_t]);
        let (sfx, sfz) = (&mut sums.fx[..n_t], &mut sums.fz[..n_t]);
        let (srfx, srfz) = (&mut sums.rfx[..n_t], &mut sums.rfz[..n_t]);
        for n in 0..n_t {
            let sine = if sines[n].abs() <= limit {
                sines[n]
            } else {
                0.0
            };
            let turn = asin_series::<TERMS>(sine);
            let m_h = self.c2 * rate[n];
            let fx_n = (-m_h * zs[n + 1]).mul_add(turn, fx[n]);
            let fz_n = (-m_h).mul_add(zs[n + 2] - zs[n], fz[n]);
            sfx[n] += fx_n;
            sfz[n] += fz_n;
            srfx[n] = self.lever.mul_add(fx_n, srfx[n]);
            srfz[n] = self.lever.mul_add(fz_n, srfz[n]);
        }
        limit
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

/// Add one element's local Jacobian entries (module doc), weighted by
/// `λ⁰, λ¹, λ²`, and its added-mass loads to `jacobian`. Call right after
/// [`accumulate`] for the same element (it reads the scratch that leaves).
#[inline(always)]
pub(super) fn add_jacobian(
    k: &ElementConstants,
    u: &GroupVelocity,
    time: &TimeFactors,
    scratch: &mut ElementScratch,
    jacobian: &mut JacobianSums,
) {
    let n_t = u.area_per_chord.len();
    let lever = k.lever_m;
    let [k1, k2, k3] = multiplied_out(k.section);
    let c2 = if k.added_mass {
        k.chord_m * k.chord_m
    } else {
        0.0
    };
    // The turns: the widest series, the library atan2 beyond it.
    let limit = SERIES[SERIES.len() - 1].1;
    {
        let (sines, turns) = (&scratch.sines[..n_t], &mut scratch.turns[..n_t]);
        for n in 0..n_t {
            let inside = k.added_mass && sines[n].abs() <= limit;
            turns[n] = asin_series::<13>(if inside { sines[n] } else { 0.0 });
        }
        if k.added_mass {
            for n in 0..n_t {
                let inside = sines[n].abs() <= limit; // false for NaN
                if !inside {
                    let (cross, dot) = cross_dot(&scratch.xs, &scratch.zs, n);
                    turns[n] = cross.atan2(dot);
                }
            }
        }
    }
    let vy = &u.offset[1][..n_t];
    let py = &u.per_lever[1][..n_t];
    let half_rho_area = &time.half_rho_area[..n_t];
    let rate = &time.added_mass_rate[..n_t];
    let (xs, zs, inv_rs) = (
        &scratch.xs[..n_t + 2],
        &scratch.zs[..n_t + 2],
        &scratch.inv_rs[..n_t + 2],
    );
    let (fx, fz, turns) = (
        &scratch.fx[..n_t],
        &scratch.fz[..n_t],
        &scratch.turns[..n_t],
    );
    let weights = [1.0, lever, lever * lever];
    let inputs = EntryInputs {
        k1,
        k2,
        k3,
        lever,
        chord: k.chord_m,
        c2,
        vy,
        py,
        half_rho_area,
        rate,
        xs,
        zs,
        inv_rs,
        fx,
        fz,
        turns,
    };
    // Blocks of time points: the entries go to a local array (which the
    // compiler knows aliases nothing), then into the sums.
    const BLOCK: usize = 64;
    let mut block = [[0.0f64; BLOCK]; ENTRIES + 2];
    for start in (0..n_t).step_by(BLOCK) {
        let len = BLOCK.min(n_t - start);
        for i in 0..len {
            for (b, e) in block.iter_mut().zip(inputs.entries(start + i)) {
                b[i] = e;
            }
        }
        for (set, weight) in jacobian.entries.iter_mut().zip(weights) {
            for (sum, entry) in set.iter_mut().zip(&block) {
                for (s, e) in sum[start..start + len].iter_mut().zip(&entry[..len]) {
                    *s = weight.mul_add(*e, *s);
                }
            }
        }
        let [ax, az, arx, arz] = &mut jacobian.added_mass;
        for (i, n) in (start..start + len).enumerate() {
            let (fx_am, fz_am) = (block[ENTRIES][i], block[ENTRIES + 1][i]);
            ax[n] += fx_am;
            az[n] += fz_am;
            arx[n] = lever.mul_add(fx_am, arx[n]);
            arz[n] = lever.mul_add(fz_am, arz[n]);
        }
    }
}

/// What [`add_jacobian`] reads per time point.
struct EntryInputs<'a> {
    k1: f64,
    k2: f64,
    k3: f64,
    lever: f64,
    chord: f64,
    /// `c²`, or 0 without added mass.
    c2: f64,
    vy: &'a [f64],
    py: &'a [f64],
    half_rho_area: &'a [f64],
    rate: &'a [f64],
    xs: &'a [f64],
    zs: &'a [f64],
    inv_rs: &'a [f64],
    fx: &'a [f64],
    fz: &'a [f64],
    turns: &'a [f64],
}

impl EntryInputs<'_> {
    /// Entries 0–9 at time point `n` (module doc), then the added-mass loads
    /// `F_x,am`, `F_z,am`.
    #[inline(always)]
    fn entries(&self, n: usize) -> [f64; ENTRIES + 2] {
        // Halo index n + 1 is time point n.
        let (x, z, inv_r) = (self.xs[n + 1], self.zs[n + 1], self.inv_rs[n + 1]);
        let y = self.lever.mul_add(self.py[n], self.vy[n]);
        let t = inv_r * inv_r;
        let (s2, cos2) = (z * z * t, x * x * t);
        let omega = (self.chord * self.half_rho_area[n]) * inv_r; // w / U²
        let w = omega * (x * x + z * z + y * y);
        let (g1, g2) = (self.k1 * s2 - self.k3, self.k1 * s2 - self.k2);
        let (px, pz) = (omega * x * g1, omega * z * g2);
        let (ax, az) = (2.0 * px - t * self.fx[n], 2.0 * pz - t * self.fz[n]);
        let m = 2.0 * w * self.k1 * t;
        let m_h = self.c2 * self.rate[n];
        let g = m_h * z;
        // ∂β/∂(x, z) = (−z t, x t) at the neighbours n − 1, n + 1.
        let (tp, tq) = (
            self.inv_rs[n] * self.inv_rs[n],
            self.inv_rs[n + 2] * self.inv_rs[n + 2],
        );
        [
            x * ax + w * g1 - m * x * x * s2,
            2.0 * y * px,
            z * ax + m * x * z * cos2 - m_h * self.turns[n],
            x * az - m * x * z * s2,
            2.0 * y * pz,
            z * az + w * g2 + m * z * z * cos2,
            -g * (self.zs[n] * tp),
            g * (self.xs[n] * tp),
            g * (self.zs[n + 2] * tq),
            -g * (self.xs[n + 2] * tq),
            -g * self.turns[n],
            -m_h * (self.zs[n + 2] - self.zs[n]),
        ]
    }
}
