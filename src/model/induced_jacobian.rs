//! `∂F̄1/∂v`: how the mean force on one wing in stroke-plane axes changes
//! with the induced velocity `v = (v_x1, v_z1)`, summed in the same
//! blade-element pass that computes the force (for the Newton start of the
//! momentum iteration, `model/momentum.rs`).
//!
//! The induced velocity enters every element's blade-axis velocity as
//! `u4 = offset + λ per_lever + M v` (eqs 43–44), with `M` the
//! stroke-plane → blade rotation of the element's group at each time point,
//! so `∂u4/∂v_x1` and `∂u4/∂v_z1` are the columns 0 and 2 of `M`, the same
//! for every element of a group. Along a direction `δu = (a, b, c)` the
//! quasi-steady loads of `model/element_loads.rs` (its module doc: `t = 1/r²`,
//! `w = q/r`, `ω = w/U²`, `p_x = ω x (K₁s² − K₃)`, `p_z = ω z (K₁s² − K₂)`,
//! `m = 2wK₁t`) change by
//!
//! ```text
//! δF_x = (2p_x − t F_x) h + 2 y b p_x + w (K₁s² − K₃) a + m x² z δβ
//! δF_z = (2p_z − t F_z) h + 2 y b p_z + w (K₁s² − K₂) c + m x z² δβ
//! h = x a + z c = ½ δ(r²),     δβ = (x c − z a) t
//! ```
//!
//! (the local Jacobian of that module doc contracted with `δu`; `δβ` is the
//! change of the in-plane angle `β = atan2(z, x) = −α`). Added mass (eqs
//! 34–35), `F_x −= m_h z_n δ_n` and `F_z −= m_h (z_{n+1} − z_{n−1})`,
//! adds `−m_h (c_n δ_n + z_n (δβ_{n+1} − δβ_{n−1}))` and
//! `−m_h (c_{n+1} − c_{n−1})`; the second is the same for every element of a
//! group but for `c²` in `m_h`, so it is added once per group with `Σ c²`.
//! The turn `δ_n` in the first is taken as `sin δ_n` (what the pass leaves in
//! the scratch): a relative error of `δ²/6` in a small term.
//!
//! The result only sets the first Newton step of the momentum iteration,
//! never the fixed point it converges to, so it need not be exact; it is,
//! apart from that turn (`induced_jacobian_matches_differences` checks it
//! against central differences of the pass).

use super::element_loads::{multiplied_out, ElementScratch, TimeFactors};
use super::kernel::{ElementConstants, GroupVelocity};

/// `∂u4/∂v_x1` and `∂u4/∂v_z1` of one group, per time point: the columns 0
/// and 2 of its stroke-plane → blade rotation (`[axis]`).
pub(super) struct InducedDirections<'a> {
    pub(super) along: [[&'a [f64]; 3]; 2],
}

/// Per group and time point, over the group's elements: `Σ ∂F_x4/∂v_x1`,
/// `Σ ∂F_z4/∂v_x1`, `Σ ∂F_x4/∂v_z1`, `Σ ∂F_z4/∂v_z1`, and the scratch of the
/// in-plane angle changes `δβ` along both directions (with a periodic halo,
/// index `n + 1` holding time point `n`).
#[derive(Debug, Default)]
pub(super) struct InducedSums {
    pub(super) sums: [Vec<f64>; 4],
    turn_rates: [Vec<f64>; 2],
    /// `Σ c²` over the group's elements (for the added-mass `F_z` term).
    chord_squares: f64,
}

impl InducedSums {
    /// Zero the sums for `n_t` time points.
    pub(super) fn reset(&mut self, n_t: usize) {
        for v in &mut self.sums {
            v.clear();
            v.resize(n_t, 0.0);
        }
        for v in &mut self.turn_rates {
            v.clear();
            v.resize(n_t + 2, 0.0);
        }
        self.chord_squares = 0.0;
    }
}

/// Add one element's `∂F4/∂v` (module doc) to its group's sums. Call right
/// after [`accumulate`](super::element_loads::accumulate) for the same
/// element (it reads the scratch that leaves).
#[inline(always)]
pub(super) fn add_element(
    k: &ElementConstants,
    u: &GroupVelocity,
    time: &TimeFactors,
    directions: &InducedDirections,
    scratch: &ElementScratch,
    out: &mut InducedSums,
) {
    let n_t = u.area_per_chord.len();
    let (xs, zs, inv_rs) = scratch.halo();
    let (xs, zs, inv_rs) = (&xs[..n_t + 2], &zs[..n_t + 2], &inv_rs[..n_t + 2]);
    let (fx, fz, sines) = scratch.loads_and_sines();
    let (fx, fz, sines) = (&fx[..n_t], &fz[..n_t], &sines[..n_t]);
    let [k1, k2, k3] = multiplied_out(k.section);
    let lever = k.lever_m;
    let (vy, py) = (&u.offset[1][..n_t], &u.per_lever[1][..n_t]);
    let half_rho_area = &time.half_rho_area[..n_t];
    let rate = &time.added_mass_rate[..n_t];
    let c2 = if k.added_mass {
        k.chord_m * k.chord_m
    } else {
        0.0
    };
    out.chord_squares += c2;
    let InducedSums {
        sums, turn_rates, ..
    } = out;
    let [[ax, bx, cx], [az, bz, cz]] = directions.along.map(|d| d.map(|c| &c[..n_t]));
    if k.added_mass {
        for (rates, (a, c)) in turn_rates.iter_mut().zip([(ax, cx), (az, cz)]) {
            let rates = &mut rates[..n_t + 2];
            for n in 0..n_t {
                let (x, z, inv_r) = (xs[n + 1], zs[n + 1], inv_rs[n + 1]);
                rates[n + 1] = x.mul_add(c[n], -(z * a[n])) * (inv_r * inv_r);
            }
            (rates[0], rates[n_t + 1]) = (rates[n_t], rates[1]);
        }
    }
    let [sx_x, sz_x, sx_z, sz_z] = sums;
    let (sx_x, sz_x) = (&mut sx_x[..n_t], &mut sz_x[..n_t]);
    let (sx_z, sz_z) = (&mut sx_z[..n_t], &mut sz_z[..n_t]);
    let [rx, rz] = &*turn_rates;
    let (rx, rz) = (&rx[..n_t + 2], &rz[..n_t + 2]);
    for n in 0..n_t {
        let (x, z, inv_r) = (xs[n + 1], zs[n + 1], inv_rs[n + 1]);
        let y = lever.mul_add(py[n], vy[n]);
        let t = inv_r * inv_r;
        let omega = (k.chord_m * half_rho_area[n]) * inv_r; // w / U²
        let w = omega * x.mul_add(x, z.mul_add(z, y * y));
        let s2 = z * z * t;
        let (g1, g2) = (k1.mul_add(s2, -k3), k1.mul_add(s2, -k2));
        let (px, pz) = (omega * x * g1, omega * z * g2);
        let (qx, qz) = (2.0 * px - t * fx[n], 2.0 * pz - t * fz[n]);
        let m = 2.0 * w * k1 * t;
        let (turn_x, turn_z) = (m * x * x * z, m * x * z * z);
        let (wg1, wg2) = (w * g1, w * g2);
        let m_h = c2 * rate[n];
        let turn = if sines[n].abs() <= 1.0 { sines[n] } else { 0.0 };
        let (pxy, pzy) = (2.0 * y * px, 2.0 * y * pz);
        // Along v_x1: δu = (ax, bx, cx); along v_z1: (az, bz, cz).
        let (h_x, h_z) = (x.mul_add(ax[n], z * cx[n]), x.mul_add(az[n], z * cz[n])); // ½ δ(r²)
        let beta_x = x.mul_add(cx[n], -(z * ax[n])) * t;
        let beta_z = x.mul_add(cz[n], -(z * az[n])) * t;
        let added_x = m_h * cx[n].mul_add(turn, z * (rx[n + 2] - rx[n]));
        let added_z = m_h * cz[n].mul_add(turn, z * (rz[n + 2] - rz[n]));
        let fx_x = qx.mul_add(h_x, pxy.mul_add(bx[n], wg1.mul_add(ax[n], turn_x * beta_x)));
        let fz_x = qz.mul_add(h_x, pzy.mul_add(bx[n], wg2.mul_add(cx[n], turn_z * beta_x)));
        let fx_z = qx.mul_add(h_z, pxy.mul_add(bz[n], wg1.mul_add(az[n], turn_x * beta_z)));
        let fz_z = qz.mul_add(h_z, pzy.mul_add(bz[n], wg2.mul_add(cz[n], turn_z * beta_z)));
        sx_x[n] += fx_x - added_x;
        sz_x[n] += fz_x;
        sx_z[n] += fx_z - added_z;
        sz_z[n] += fz_z;
    }
}

/// After every element: the added-mass `F_z` term of the group (module doc)
/// with `Σ c²`.
#[inline(always)]
pub(super) fn finish_group(
    time: &TimeFactors,
    directions: &InducedDirections,
    out: &mut InducedSums,
) {
    let n_t = time.added_mass_rate.len();
    let rate = &time.added_mass_rate[..n_t];
    let c2 = out.chord_squares;
    if c2 == 0.0 || n_t < 2 {
        return;
    }
    for (d, sum) in directions.along.iter().zip([1, 3]) {
        let c = &d[2][..n_t];
        let sum = &mut out.sums[sum][..n_t];
        for n in 0..n_t {
            let (p, q) = ((n + n_t - 1) % n_t, (n + 1) % n_t);
            sum[n] -= c2 * rate[n] * (c[q] - c[p]);
        }
    }
}
