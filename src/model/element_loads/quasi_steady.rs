//! The quasi-steady loads of one element over the beat (eqs 27–33
//! multiplied out, module doc of [`super`]), and the reciprocal square root
//! they take `1/r` from.

use super::{multiplied_out, ElementScratch, TimeFactors};
use crate::model::kernel::{ElementConstants, GroupVelocity};

/// Eqs 27–33 multiplied out (module doc): velocity, `x`, `z`, `1/r` into the
/// halo arrays and the quasi-steady loads.
#[inline(always)]
pub(super) fn quasi_steady(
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
pub(super) fn inverse_sqrt(r2: f64) -> f64 {
    let seed = 1.0f32 / (r2.clamp(1e-30, 1e30) as f32).sqrt();
    let mut y = f64::from(seed);
    for _ in 0..2 {
        let half_r2_y = 0.5 * r2 * y;
        y *= (-half_r2_y).mul_add(y, 1.5);
    }
    y
}
