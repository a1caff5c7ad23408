//! Added mass (eqs 34–35) of one element over the beat, added with its
//! quasi-steady loads to the group's sums: the turn `δ` by the odd Taylor
//! series of `asin` where it is exact to rounding, the library `atan2`
//! beyond (module doc of [`super`]).

use super::{ElementScratch, TimeFactors};
use crate::model::finite_difference::ASIN_TAYLOR;
use crate::model::kernel::{ElementConstants, GroupSums};

/// `(TERMS, largest |s|)`: the series of [`asin_series`] with `TERMS` terms
/// after `s` (degree `2 TERMS + 1`) is exact to rounding for `|s|` up to the
/// bound: its remainder, below `a_{TERMS+1} s^{2 TERMS + 2} / (1 − s²)`
/// relative, is under 2⁻⁵⁴.
pub(super) const SERIES: [(usize, f64); 5] = [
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
pub(super) fn asin_series<const TERMS: usize>(s: f64) -> f64 {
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

/// Eqs 34–35 and the group sums; see the module doc for the turn.
#[inline(always)]
pub(super) fn added_mass(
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
pub(super) fn cross_dot(xs: &[f64], zs: &[f64], n: usize) -> (f64, f64) {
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
