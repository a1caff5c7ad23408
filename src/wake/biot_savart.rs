//! Regularised Biot–Savart law for vortex points (thesis eqs 74–75).
//!
//! A vortex point `k` at `x_k` stands for the piece of its filament around it:
//! circulation `Γ_k`, vector length `dl_k` along the filament, vector strength
//! `α_k = Γ_k dl_k` (m³/s). (Eq 74 writes `Γ d̂`; without the length `dl` it
//! would not be a velocity — the vector-particle form `α = Γ dl` is the
//! standard reading.) Eq 74 with the core of eq 75 is
//!
//! ```text
//! v(x) = α_k × (x − x_k) / (4π |x − x_k|³) · f(h, r_c),   f = h² / √(r_c⁴ + h⁴)   (eqs 74–75)
//! ```
//!
//! `f` is the Vatistas n = 2 core (Bagai & Leishman): a straight line vortex
//! with this core has tangential speed `Γ h / (2π √(r_c⁴ + h⁴))`, maximal at
//! `h = r_c`. Three kernels ([`VortexKernel`]):
//!
//! * [`VortexKernel::Segment`] (default): the point is the straight segment
//!   `x_k ± dl_k/2` it stands for, and eq 74 is integrated along it. `h`, the
//!   perpendicular distance from `x` to the line along `d̂_k` (the thesis's
//!   definition), is the same for every point of that segment, so the
//!   integral is exact: the classical segment formula
//!   `Γ/(4π) (r1 × r2)/|r1 × r2|² · r0·(r̂1 − r̂2)` times `f(h)` — the
//!   "straight-line segment with a desingularised core" of the rotor free-wake
//!   methods the thesis follows. Far from the segment (`|r| ≫ |dl|`) it is eq
//!   74; near it, it is a cored line vortex whose speed vanishes on the axis
//!   (`Γ h/(2π r_c²)`).
//! * [`VortexKernel::Point`]: eq 74 as printed, lumped at `x_k`, `h` the
//!   perpendicular distance to the line along `d̂_k`, `h = |α × r|/|α|`.
//!   Bounded, `|v| ≤ |α|/(4π r_c²)`, but that bound is *reached* as `h → 0`
//!   beside the point: a lumped point with this core does not slow down near
//!   its centre the way a line vortex does, so two opposite points a few
//!   millimetres apart drive each other at `|α|/(4π r_c²)` — tens of m/s for
//!   the wake of a retracting wing, where the thesis saw "overprediction of
//!   induced velocity" (§5.6.2). Kept for reproducing that behaviour.
//! * [`VortexKernel::RadialBlob`]: eq 74 lumped with `h = |x − x_k|` (an
//!   isotropic blob); same bound.
//!
//! A coincident pair (`r = 0`) contributes exactly zero in every kernel.
//!
//! # Speed and determinism
//!
//! [`induced_velocities`] runs over the targets in parallel with rayon, in
//! blocks of [`LANES`] targets; each target's sum runs over the sources in
//! their stored order, so the result is bit-identical for any number of
//! threads (and to a plain scalar double loop). The block kernel is written
//! branch-free so the compiler vectorises across the lanes; on x86-64 it is
//! also compiled for AVX2 and chosen at run time — Rust never contracts
//! `a * b + c` into a fused multiply-add, so both builds round identically.
//! A pair costs about 30 flops plus one square root and one division (point
//! kernels) or three square roots and one division (segment kernel).

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::model::geometry::Point;

/// Targets handled together by the block kernel.
pub const LANES: usize = 8;

/// Below this the denominator is treated as zero (the numerator is then zero too).
const TINY: f64 = 1e-300;

/// How a vortex point induces velocity.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum VortexKernel {
    /// Eq 74 integrated along the straight segment `x_k ± dl/2`, core at the
    /// perpendicular distance to it.
    #[default]
    Segment,
    /// Eq 74 lumped at the point, core at the perpendicular distance to the
    /// filament direction (the thesis as printed).
    Point,
    /// Eq 74 lumped at the point, core at the distance to the point.
    RadialBlob,
}

/// The viscous core of eq 75 and the kernel it is applied with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct CoreModel {
    /// Core radius `r_c` (m): the radius of maximum tangential speed.
    pub radius_m: f64,
    /// How a vortex point induces velocity.
    pub kernel: VortexKernel,
}

impl CoreModel {
    /// The core factor `f(h, r_c) = h² / √(r_c⁴ + h⁴)` (eq 75).
    pub fn factor(&self, h: f64) -> f64 {
        let h2 = h * h;
        let rc2 = self.radius_m * self.radius_m;
        if h2 == 0.0 {
            0.0
        } else {
            h2 / (rc2 * rc2 + h2 * h2).sqrt()
        }
    }
}

/// Vortex points in structure-of-arrays form for one [`CoreModel`].
///
/// Point kernels store the position, `α/4π` and `1/|α/4π|²`; the segment
/// kernel stores the segment start `x − dl/2`, the segment vector `dl`,
/// `Γ/(4π|dl|²)` and `1/|dl|²`.
#[derive(Debug, Clone)]
pub struct Sources {
    core: CoreModel,
    px: Vec<f64>,
    py: Vec<f64>,
    pz: Vec<f64>,
    qx: Vec<f64>,
    qy: Vec<f64>,
    qz: Vec<f64>,
    w: Vec<f64>,
    u: Vec<f64>,
}

impl Sources {
    /// No sources, for `core`.
    pub fn new(core: CoreModel) -> Sources {
        Sources::with_capacity(core, 0)
    }

    /// Room for `n` sources.
    pub fn with_capacity(core: CoreModel, n: usize) -> Sources {
        Sources {
            core,
            px: Vec::with_capacity(n),
            py: Vec::with_capacity(n),
            pz: Vec::with_capacity(n),
            qx: Vec::with_capacity(n),
            qy: Vec::with_capacity(n),
            qz: Vec::with_capacity(n),
            w: Vec::with_capacity(n),
            u: Vec::with_capacity(n),
        }
    }

    /// The core model these sources are laid out for.
    pub fn core(&self) -> &CoreModel {
        &self.core
    }

    /// Remove every source, keeping the allocation.
    pub fn clear(&mut self) {
        for v in [
            &mut self.px,
            &mut self.py,
            &mut self.pz,
            &mut self.qx,
            &mut self.qy,
            &mut self.qz,
            &mut self.w,
            &mut self.u,
        ] {
            v.clear();
        }
    }

    /// Add a vortex point at `position` with vector strength
    /// `strength = Γ dl` (m³/s) and circulation `Γ` (m²/s; only its ratio to
    /// the strength, the segment `dl`, matters, and only for the segment kernel).
    pub fn push(&mut self, position: Point, strength: Point, circulation: f64) {
        let k = 1.0 / (4.0 * std::f64::consts::PI);
        match self.core.kernel {
            VortexKernel::Segment => {
                let dl = if circulation != 0.0 {
                    strength.map(|a| a / circulation)
                } else {
                    [0.0; 3]
                };
                let l2 = dl[0] * dl[0] + dl[1] * dl[1] + dl[2] * dl[2];
                let (g, inv_l2) = if l2 > 0.0 && l2.is_finite() {
                    (circulation * k / l2, 1.0 / l2)
                } else {
                    (0.0, 0.0)
                };
                self.px.push(position[0] - 0.5 * dl[0]);
                self.py.push(position[1] - 0.5 * dl[1]);
                self.pz.push(position[2] - 0.5 * dl[2]);
                self.qx.push(dl[0]);
                self.qy.push(dl[1]);
                self.qz.push(dl[2]);
                self.w.push(g);
                self.u.push(inv_l2);
            }
            VortexKernel::Point | VortexKernel::RadialBlob => {
                let a = strength.map(|x| x * k);
                let a2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
                self.px.push(position[0]);
                self.py.push(position[1]);
                self.pz.push(position[2]);
                self.qx.push(a[0]);
                self.qy.push(a[1]);
                self.qz.push(a[2]);
                self.w.push(if a2 > 0.0 { 1.0 / a2 } else { 0.0 });
                self.u.push(0.0);
            }
        }
    }

    /// Number of sources.
    pub fn len(&self) -> usize {
        self.px.len()
    }

    /// True when there are no sources.
    pub fn is_empty(&self) -> bool {
        self.px.is_empty()
    }
}

/// Induced velocity of all `sources` at one `target` (m/s).
pub fn induced_velocity(sources: &Sources, target: Point) -> Point {
    let out = block(sources, &[target; LANES]);
    out[0]
}

/// Induced velocity of all `sources` at every target (m/s), in parallel over
/// the targets; bit-identical for any rayon thread count.
pub fn induced_velocities(sources: &Sources, targets: &[Point]) -> Vec<Point> {
    let mut out = vec![[0.0; 3]; targets.len()];
    induced_velocities_into(sources, targets, &mut out);
    out
}

/// As [`induced_velocities`], writing into `out` (same length as `targets`).
pub fn induced_velocities_into(sources: &Sources, targets: &[Point], out: &mut [Point]) {
    let never = AtomicBool::new(false);
    // Never cancelled, so it always completes.
    let _ = induced_velocities_until(sources, targets, out, &never);
}

/// As [`induced_velocities_into`], but every block of [`LANES`] targets
/// first looks at `cancel`: once it is raised the remaining blocks are
/// skipped and the call returns [`Cancelled`] (`out` is then incomplete).
/// One relaxed load per block, so a step of a large wake stops within
/// microseconds of the flag.
pub fn induced_velocities_until(
    sources: &Sources,
    targets: &[Point],
    out: &mut [Point],
    cancel: &AtomicBool,
) -> Result<(), Cancelled> {
    assert_eq!(targets.len(), out.len(), "one output per target");
    out.par_chunks_mut(LANES)
        .zip(targets.par_chunks(LANES))
        .with_min_len(2)
        .for_each(|(o, t)| {
            if cancel.load(Ordering::Relaxed) {
                return;
            }
            let mut lanes = [t[t.len() - 1]; LANES];
            lanes[..t.len()].copy_from_slice(t);
            let v = block(sources, &lanes);
            o.copy_from_slice(&v[..t.len()]);
        });
    if cancel.load(Ordering::Relaxed) {
        return Err(Cancelled);
    }
    Ok(())
}

/// A computation stopped because its cancel flag was raised.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cancelled;

fn block(sources: &Sources, targets: &[Point; LANES]) -> [Point; LANES] {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU supports the features this build enables.
            return unsafe { block_avx2(sources, targets) };
        }
    }
    block_generic(sources, targets)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn block_avx2(sources: &Sources, targets: &[Point; LANES]) -> [Point; LANES] {
    block_generic(sources, targets)
}

#[inline(always)]
fn block_generic(sources: &Sources, targets: &[Point; LANES]) -> [Point; LANES] {
    match sources.core.kernel {
        VortexKernel::Segment => segment_kernel(sources, targets),
        VortexKernel::Point => point_kernel::<true>(sources, targets),
        VortexKernel::RadialBlob => point_kernel::<false>(sources, targets),
    }
}

#[inline(always)]
fn point_kernel<const PERPENDICULAR: bool>(
    s: &Sources,
    targets: &[Point; LANES],
) -> [Point; LANES] {
    let rc2 = s.core.radius_m * s.core.radius_m;
    let rc4 = rc2 * rc2;
    let tx: [f64; LANES] = std::array::from_fn(|l| targets[l][0]);
    let ty: [f64; LANES] = std::array::from_fn(|l| targets[l][1]);
    let tz: [f64; LANES] = std::array::from_fn(|l| targets[l][2]);
    let mut vx = [0.0; LANES];
    let mut vy = [0.0; LANES];
    let mut vz = [0.0; LANES];
    let n = s.len();
    let (xs, ys, zs) = (&s.px[..n], &s.py[..n], &s.pz[..n]);
    let (axs, ays, azs, ias) = (&s.qx[..n], &s.qy[..n], &s.qz[..n], &s.w[..n]);
    for j in 0..n {
        let (sx, sy, sz) = (xs[j], ys[j], zs[j]);
        let (ax, ay, az, ia) = (axs[j], ays[j], azs[j], ias[j]);
        for l in 0..LANES {
            let rx = tx[l] - sx;
            let ry = ty[l] - sy;
            let rz = tz[l] - sz;
            let cx = ay * rz - az * ry;
            let cy = az * rx - ax * rz;
            let cz = ax * ry - ay * rx;
            let r2 = rx * rx + ry * ry + rz * rz;
            let factor = if PERPENDICULAR {
                // h² = |α × r|² / |α|²;  v = (α × r) h² / (|r|³ √(r_c⁴ + h⁴)).
                let h2 = (cx * cx + cy * cy + cz * cz) * ia;
                let den = r2 * r2 * r2 * (rc4 + h2 * h2);
                h2 / den.max(TINY).sqrt()
            } else {
                // h = |r|:  v = (α × r) / (|r| √(r_c⁴ + r⁴)).
                let den = r2 * (rc4 + r2 * r2);
                1.0 / den.max(TINY).sqrt()
            };
            vx[l] += cx * factor;
            vy[l] += cy * factor;
            vz[l] += cz * factor;
        }
    }
    std::array::from_fn(|l| [vx[l], vy[l], vz[l]])
}

/// Straight segment from `A` with vector `r0`, circulation `Γ`, at `P`:
/// `r1 = P − A`, `r2 = r1 − r0`, `r1 × r2 = r0 × r1`, `h² = |r0 × r1|²/|r0|²`,
/// `v = Γ/(4π|r0|²) (r0 × r1) ((r0·r1)|r2| − (r0·r2)|r1|) / √(|r1|²|r2|²(r_c⁴ + h⁴))`.
#[inline(always)]
fn segment_kernel(s: &Sources, targets: &[Point; LANES]) -> [Point; LANES] {
    let rc2 = s.core.radius_m * s.core.radius_m;
    let rc4 = rc2 * rc2;
    let tx: [f64; LANES] = std::array::from_fn(|l| targets[l][0]);
    let ty: [f64; LANES] = std::array::from_fn(|l| targets[l][1]);
    let tz: [f64; LANES] = std::array::from_fn(|l| targets[l][2]);
    let mut vx = [0.0; LANES];
    let mut vy = [0.0; LANES];
    let mut vz = [0.0; LANES];
    let n = s.len();
    let (xs, ys, zs) = (&s.px[..n], &s.py[..n], &s.pz[..n]);
    let (lxs, lys, lzs) = (&s.qx[..n], &s.qy[..n], &s.qz[..n]);
    let (gs, us) = (&s.w[..n], &s.u[..n]);
    for j in 0..n {
        let (sx, sy, sz) = (xs[j], ys[j], zs[j]);
        let (lx, ly, lz, g, inv_l2) = (lxs[j], lys[j], lzs[j], gs[j], us[j]);
        for l in 0..LANES {
            let r1x = tx[l] - sx;
            let r1y = ty[l] - sy;
            let r1z = tz[l] - sz;
            let r2x = r1x - lx;
            let r2y = r1y - ly;
            let r2z = r1z - lz;
            let cx = ly * r1z - lz * r1y;
            let cy = lz * r1x - lx * r1z;
            let cz = lx * r1y - ly * r1x;
            let a = r1x * r1x + r1y * r1y + r1z * r1z;
            let b = r2x * r2x + r2y * r2y + r2z * r2z;
            let h2 = (cx * cx + cy * cy + cz * cz) * inv_l2;
            let d = rc4 + h2 * h2;
            let n1 = a.sqrt();
            let n2 = b.sqrt();
            let dot1 = lx * r1x + ly * r1y + lz * r1z;
            let dot2 = lx * r2x + ly * r2y + lz * r2z;
            let num = dot1 * n2 - dot2 * n1;
            let den = (a * b * d).max(TINY).sqrt();
            let factor = g * num / den;
            vx[l] += cx * factor;
            vy[l] += cy * factor;
            vz[l] += cz * factor;
        }
    }
    std::array::from_fn(|l| [vx[l], vy[l], vz[l]])
}

/// Closed form: speed induced at perpendicular distance `h` by a straight
/// filament of circulation `Γ` whose ends subtend angles `θ1`, `θ2` (measured
/// from the filament direction), `(Γ / 4πh)(cos θ1 − cos θ2)`, times the core
/// factor `f(h)` (exact for [`VortexKernel::Segment`] and, in the limit of many
/// points, [`VortexKernel::Point`]).
pub fn straight_filament_speed(
    circulation: f64,
    h: f64,
    cos_theta1: f64,
    cos_theta2: f64,
    core: &CoreModel,
) -> f64 {
    circulation / (4.0 * std::f64::consts::PI * h) * (cos_theta1 - cos_theta2) * core.factor(h)
}

/// Thin-ring self-induced speed for a ring of radius `R` and circulation `Γ`
/// discretised into many vortex points (many per core, the continuum limit)
/// with `r_c ≪ R`:
///
/// * [`VortexKernel::RadialBlob`]: `V = Γ/(4πR) (ln(8R/r_c) − ½ ln 2)` —
///   Kelvin's form `ln(8R/a) − C` with `C = ½ ln 2 ≈ 0.347`;
/// * [`VortexKernel::Segment`] and [`VortexKernel::Point`]:
///   `V = Γ/(8πR) ln(8√2 R/r_c)` — *half* Kelvin's logarithm. On a curved
///   filament the perpendicular distance from a point to its neighbour's
///   tangent line is second order in their separation, `h = 2R sin²(ψ/2)`, so
///   the core switches off the neighbours within an arc of about `√(2 r_c R)`
///   rather than `r_c`. (With segments longer than that, as in a coarse wake,
///   the segment length sets the cut-off instead.)
///
/// Derivation: the point at angle ψ contributes `Γ dψ f(h)/(16πR sin(ψ/2))`
/// (binormal); integrate with `s = sin(ψ/2)`:
/// `∫₀¹ 2/(s√(1−s²)) − 2/s ds = 2 ln 2` plus the core integral
/// `∫₀¹ 2 f/s ds`, which is `½ asinh(4R²/r_c²)` for the perpendicular
/// distance (`h = 2Rs²`) and `asinh(4R²/r_c²)` for the radial one
/// (`h = 2Rs`); then `asinh x ≈ ln 2x`.
pub fn ring_speed_asymptotic(circulation: f64, radius: f64, core: &CoreModel) -> f64 {
    let pi = std::f64::consts::PI;
    let ratio = radius / core.radius_m;
    match core.kernel {
        VortexKernel::RadialBlob => {
            circulation / (4.0 * pi * radius) * ((8.0 * ratio).ln() - 0.5 * 2f64.ln())
        }
        VortexKernel::Segment | VortexKernel::Point => {
            circulation / (8.0 * pi * radius) * (8.0 * std::f64::consts::SQRT_2 * ratio).ln()
        }
    }
}

/// The same ring speed by quadrature of the continuum integral
/// `V = Γ/(8πR) ∫₀^π f(h(ψ)) / sin(ψ/2) dψ` (no small-core approximation).
pub fn ring_speed_integral(circulation: f64, radius: f64, core: &CoreModel) -> f64 {
    let pi = std::f64::consts::PI;
    let n = 200_000;
    let d = pi / n as f64;
    let mut sum = 0.0;
    for i in 0..n {
        let psi = (i as f64 + 0.5) * d;
        let s = (0.5 * psi).sin();
        let h = match core.kernel {
            VortexKernel::Segment | VortexKernel::Point => 2.0 * radius * s * s,
            VortexKernel::RadialBlob => 2.0 * radius * s,
        };
        sum += core.factor(h) / s;
    }
    circulation / (8.0 * pi * radius) * sum * d
}

#[cfg(test)]
mod tests;
