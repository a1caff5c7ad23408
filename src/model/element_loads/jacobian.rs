//! The element's local Jacobian for the exact gradient (the "Local
//! Jacobian" section of the module doc of [`super`]): its entries weighted
//! by `λ⁰, λ¹, λ²` and summed over a group's elements ([`JacobianSums`]).

use super::added_mass::{asin_series, cross_dot, SERIES};
use super::{multiplied_out, ElementScratch, TimeFactors};
use crate::model::kernel::{ElementConstants, GroupVelocity};

/// Sums over a group's elements, per time point, of the local Jacobian
/// entries weighted by `λ⁰, λ¹, λ²` (`entries[k][e][n]`, the ten entries `e`
/// of the module doc in the order `∂F_x/∂(x, y, z)`, `∂F_z/∂(x, y, z)`,
/// `∂F_x/∂(x, z)_{n−1}`, `∂F_x/∂(x, z)_{n+1}`), and of the added-mass loads
/// `Σ F_x,am`, `Σ F_z,am`, `Σ λ F_x,am`, `Σ λ F_z,am`.
#[derive(Debug, Default)]
pub(in crate::model) struct JacobianSums {
    pub(in crate::model) entries: [[Vec<f64>; ENTRIES]; 3],
    pub(in crate::model) added_mass: [Vec<f64>; 4],
}

/// Number of accumulated local Jacobian entries.
pub(in crate::model) const ENTRIES: usize = 10;

impl JacobianSums {
    /// Zero every sum for `n_t` time points.
    pub(in crate::model) fn reset(&mut self, n_t: usize) {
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

/// Add one element's local Jacobian entries (module doc), weighted by
/// `λ⁰, λ¹, λ²`, and its added-mass loads to `jacobian`. Call right after
/// [`accumulate`](super::accumulate) for the same element (it reads the
/// scratch that leaves).
#[inline(always)]
pub(in crate::model) fn add_jacobian(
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
    set_turns(k, scratch, n_t);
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
    add_blocks(&inputs, n_t, jacobian);
}

/// The turns `δ` of the element over the beat into `scratch.turns` (for
/// [`add_jacobian`]; zero without added mass).
#[inline(always)]
fn set_turns(k: &ElementConstants, scratch: &mut ElementScratch, n_t: usize) {
    // The turns: the widest series, the library atan2 beyond it.
    let limit = SERIES[SERIES.len() - 1].1;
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

/// The entries of every time point, weighted by `λ⁰, λ¹, λ²`, and the
/// added-mass loads into `jacobian` (for [`add_jacobian`]).
#[inline(always)]
fn add_blocks(inputs: &EntryInputs, n_t: usize, jacobian: &mut JacobianSums) {
    let lever = inputs.lever;
    let weights = [1.0, lever, lever * lever];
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
