//! The blade-element inner loop: loads of one element over one wingbeat.
//!
//! This is the hot loop of the whole workbench (an optimisation runs it some
//! 10⁸ times), so it is written branch-free over contiguous slices to let the
//! compiler vectorise it, and compiled twice: for the baseline target and, on
//! x86-64 machines that have them, for AVX2 + FMA, chosen at run time. Rust
//! never contracts `a * b + c` into a fused multiply-add on its own, so both
//! builds round identically and give bit-identical results.
//!
//! Per time point `n` (docs/model.md#section-forces, eqs 27–35, 39, 46), with the element's
//! blade-axis velocity `u4 = offset + λ per_lever` (see `model/beat.rs`):
//!
//! ```text
//! q = ½ ρ |u4|² s,  s = e c Δr
//! (F_x4, F_z4) = q (c_l sin α − c_d cos α,  c_l cos α + c_d sin α)
//! α̇ = (α_{n+1} − α_{n−1}) / 2Δt (unwrapped),   u̇_z4 = (u_{z,n+1} − u_{z,n−1}) / 2Δt
//! F_x4 += (π/4) ρ c s u_z4 α̇,    F_z4 −= (π/4) ρ c s u̇_z4
//! ```
//!
//! The unwrapped difference `α_{n−1} − α_{n+1}` is the signed turn `δ` between
//! the neighbouring in-plane velocity vectors, formed without forming α: with
//! `cross = u_{n−1} × u_{n+1}`, `dot = u_{n−1} · u_{n+1}` (in-plane) and the
//! reciprocal in-plane speeds `1/r` the section loads need anyway,
//! `sin δ = cross / (r_{n−1} r_{n+1})`, and for the small turns between
//! neighbouring time points (`|tan δ| < 1/8`, `dot > 0`) `δ` is the series
//! [`small_angle_from_sine`] of `sin δ`, exact to rounding and free of
//! divisions; other points (rare; a zero velocity among them) use `atan2`.
//!
//! Per element two loops over the time points, four at a time in AVX2
//! registers: velocity and quasi-steady loads (one division `1/r²`, one
//! square root, ~36 flops), then added mass from the neighbours (~44 flops,
//! no division; the neighbours come from a periodic halo, so the ends of the
//! beat need no special case), and the group sums (~6 flops). The first loop
//! is bound by the divider (division and square root share it), the second
//! by the two floating-point ports.

use super::finite_difference::small_angle_from_sine;

/// Constants of one element in one pass.
#[derive(Debug, Clone, Copy)]
pub struct ElementConstants {
    /// Element chord `c_j` (m).
    pub chord_m: f64,
    /// Lever `λ` (`r` on the arm, `r − w` on the hand): the element's velocity
    /// is `offset + λ per_lever`, and the torque sums weigh its loads by `λ`.
    pub lever_m: f64,
    /// Air density ρ.
    pub air_density: f64,
    /// `1 / (2Δt)`, or 0 for a non-flapping wing.
    pub half_inv_dt: f64,
    /// Include added mass.
    pub added_mass: bool,
    /// `A`, `B`, `C` of eqs 27–28.
    pub section: [f64; 3],
}

/// Per-time-point velocity field of the group the element belongs to.
pub struct GroupVelocity<'a> {
    /// Blade-axis velocity at zero lever, including the induced velocity.
    pub offset: [&'a [f64]; 3],
    /// Blade-axis velocity per metre of lever.
    pub per_lever: [&'a [f64]; 3],
    /// `e Δr` per time point.
    pub area_per_chord: &'a [f64],
}

/// Per-time-point accumulators of a group of elements.
pub struct GroupSums<'a> {
    /// `Σ F_x4`.
    pub fx: &'a mut [f64],
    /// `Σ F_z4`.
    pub fz: &'a mut [f64],
    /// `Σ λ F_x4`.
    pub rfx: &'a mut [f64],
    /// `Σ λ F_z4`.
    pub rfz: &'a mut [f64],
    /// The first element of the group: set the sums rather than add to them.
    pub first: bool,
}

/// Length of the scratch [`accumulate`] needs for `n_t` time points.
pub const fn scratch_len(n_t: usize) -> usize {
    3 * (n_t + 2) + 4 * n_t
}

/// Add one element's blade-axis loads over the beat to the group sums.
/// `scratch` must hold at least [`scratch_len`] values (at least three time
/// points).
pub fn accumulate(
    k: &ElementConstants,
    u: &GroupVelocity,
    sums: &mut GroupSums,
    scratch: &mut [f64],
) {
    struct Accumulate<'a, 'b, 'c> {
        k: &'a ElementConstants,
        u: &'a GroupVelocity<'b>,
        sums: &'a mut GroupSums<'c>,
        scratch: &'a mut [f64],
    }
    impl Vectorised for Accumulate<'_, '_, '_> {
        type Output = ();
        #[inline(always)]
        fn run(self) {
            accumulate_body(self.k, self.u, self.sums, self.scratch);
        }
    }
    dispatch(Accumulate {
        k,
        u,
        sums,
        scratch,
    });
}

/// The build of the vectorised loops that [`dispatch`] runs on this
/// machine (what a run's provenance records, docs/formats.md#provenance).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InstructionSet {
    /// x86-64 with AVX2 and FMA.
    Avx2Fma,
    /// The baseline target.
    Portable,
}

impl InstructionSet {
    /// What this CPU runs (checked at run time; the check is a cached load).
    #[inline(always)]
    pub fn detected() -> InstructionSet {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                return InstructionSet::Avx2Fma;
            }
        }
        InstructionSet::Portable
    }

    /// `avx2+fma` or `portable`.
    pub fn name(self) -> &'static str {
        match self {
            InstructionSet::Avx2Fma => "avx2+fma",
            InstructionSet::Portable => "portable",
        }
    }
}

/// A computation compiled twice: for the baseline target and for AVX2 + FMA
/// (see [`dispatch`]). `run` must be `#[inline(always)]`, and so must
/// everything it calls that should use the wider registers.
pub(super) trait Vectorised {
    /// What the computation returns.
    type Output;
    /// Run the computation.
    fn run(self) -> Self::Output;
}

/// Run `task`, compiled for AVX2 + FMA when the CPU has them (checked at run
/// time; the check is a cached load), else for the baseline target. Both
/// builds round identically (Rust never contracts `a * b + c`, and an
/// explicit `mul_add` is the correctly rounded fused operation in both), so
/// the choice never changes a result (`fast_pass::tests::every_build_gives_the_same_bits`).
#[inline(always)]
pub(super) fn dispatch<T: Vectorised>(task: T) -> T::Output {
    #[cfg(target_arch = "x86_64")]
    {
        if InstructionSet::detected() == InstructionSet::Avx2Fma {
            // SAFETY: the CPU supports the features this build enables.
            return unsafe { run_avx2(task) };
        }
    }
    task.run()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn run_avx2<T: Vectorised>(task: T) -> T::Output {
    task.run()
}

#[inline(always)]
pub(super) fn accumulate_body(
    k: &ElementConstants,
    u: &GroupVelocity,
    sums: &mut GroupSums,
    scratch: &mut [f64],
) {
    let n_t = u.area_per_chord.len();
    let lever = k.lever_m;
    let (ox, oy, oz) = (
        &u.offset[0][..n_t],
        &u.offset[1][..n_t],
        &u.offset[2][..n_t],
    );
    let (dx, dy, dz) = (
        &u.per_lever[0][..n_t],
        &u.per_lever[1][..n_t],
        &u.per_lever[2][..n_t],
    );
    let area_per_chord = &u.area_per_chord[..n_t];
    // x, z and 1/r with one periodic halo point at each end (index n + 1
    // holds time point n), so the added-mass loop treats every time point
    // alike; then F_x4 before added mass, F_x4, F_z4 and the fix-up flags.
    let (halo, rest) = scratch[..scratch_len(n_t)].split_at_mut(3 * (n_t + 2));
    let (xs, rest_halo) = halo.split_at_mut(n_t + 2);
    let (zs, inv_rs) = rest_halo.split_at_mut(n_t + 2);
    let (qs_x, rest) = rest.split_at_mut(n_t);
    let (fx, rest) = rest.split_at_mut(n_t);
    let (fz, flags) = rest.split_at_mut(n_t);

    // Velocity and quasi-steady loads at every time point (eqs 27–33).
    let [a, b, c] = k.section;
    let half_rho = 0.5 * k.air_density;
    {
        let (xs, zs, inv_rs) = (&mut xs[1..=n_t], &mut zs[1..=n_t], &mut inv_rs[1..=n_t]);
        for n in 0..n_t {
            let x = ox[n] + lever * dx[n];
            let y = oy[n] + lever * dy[n];
            let z = oz[n] + lever * dz[n];
            // cos α = u_x/r, sin α = −u_z/r; a zero in-plane speed gives zero load.
            let r2 = (x * x + z * z).max(f64::MIN_POSITIVE);
            let inv_r2 = 1.0 / r2;
            let inv_r = inv_r2.sqrt();
            let cos_a = x * inv_r;
            let sin_a = -z * inv_r;
            let cl = a * (2.0 * sin_a * cos_a); // eq 27
            let cd = b + c * ((x * x - z * z) * inv_r2); // eq 28
            let area = area_per_chord[n] * k.chord_m;
            let q = half_rho * (x * x + y * y + z * z) * area;
            xs[n] = x;
            zs[n] = z;
            inv_rs[n] = inv_r;
            qs_x[n] = q * (cl * sin_a - cd * cos_a); // eqs 31–33
            fz[n] = q * (cl * cos_a + cd * sin_a);
        }
    }

    let qs_x: &[f64] = qs_x;
    let fx: &[f64] = if k.added_mass {
        for v in [&mut *xs, &mut *zs, &mut *inv_rs] {
            (v[0], v[n_t + 1]) = (v[n_t], v[1]);
        }
        let (xs, zs, inv_rs) = (&*xs, &*zs, &*inv_rs);
        let added_mass_factor = 0.25 * std::f64::consts::PI * k.air_density * k.chord_m;
        let h = k.half_inv_dt;
        // At time point n (halo index n + 1): `(cross, dot)` of the in-plane
        // velocities at n − 1 and n + 1 (halo indices n and n + 2).
        let cross_dot = |n: usize| {
            let (xp, zp, xn, zn) = (xs[n], zs[n], xs[n + 2], zs[n + 2]);
            (xp * zn - zp * xn, xp * xn + zp * zn)
        };
        // Added mass (eqs 34–35) at n given the turn `α_{n−1} − α_{n+1}` of
        // the in-plane velocity.
        let added_mass = |n: usize, turn: f64| {
            let alpha_rate = -turn * h;
            let uz_rate = (zs[n + 2] - zs[n]) * h;
            let added = added_mass_factor * (area_per_chord[n] * k.chord_m);
            (qs_x[n] + added * zs[n + 1] * alpha_rate, -added * uz_rate)
        };
        // Outside the small-angle range: a turn of more than atan(1/8)
        // between neighbours, or a zero velocity (false for NaN).
        let outside = |cross: f64, dot: f64| 8.0 * cross.abs() - dot >= 0.0;
        // The turn's sine is `cross / (r_prev r_next)`: the loop needs no
        // division. Branch-free, so it vectorises; points outside the
        // series' range are redone below with `atan2` (rare).
        let mut any_outside = false;
        for n in 0..n_t {
            let (cross, dot) = cross_dot(n);
            let sine = cross * (inv_rs[n] * inv_rs[n + 2]);
            let out = outside(cross, dot);
            any_outside |= out;
            flags[n] = if out { 1.0 } else { 0.0 };
            let (fx_n, added_z) = added_mass(n, small_angle_from_sine(sine));
            fx[n] = fx_n;
            fz[n] += added_z;
        }
        if any_outside {
            for n in 0..n_t {
                if flags[n] != 0.0 {
                    let (cross, dot) = cross_dot(n);
                    fx[n] = added_mass(n, cross.atan2(dot)).0;
                }
            }
        }
        fx
    } else {
        qs_x
    };

    let (fx, fz) = (&fx[..n_t], &fz[..n_t]);
    let (fx_sum, fz_sum) = (&mut sums.fx[..n_t], &mut sums.fz[..n_t]);
    let (rfx_sum, rfz_sum) = (&mut sums.rfx[..n_t], &mut sums.rfz[..n_t]);
    if sums.first {
        for n in 0..n_t {
            fx_sum[n] = fx[n];
            fz_sum[n] = fz[n];
            rfx_sum[n] = lever * fx[n];
            rfz_sum[n] = lever * fz[n];
        }
    } else {
        for n in 0..n_t {
            fx_sum[n] += fx[n];
            fz_sum[n] += fz[n];
            rfx_sum[n] += lever * fx[n];
            rfz_sum[n] += lever * fz[n];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::finite_difference::{angle_rate, first_derivative};

    /// Straightforward loads: α from `atan2`, its rate from the unwrapped
    /// central difference of α, the section formulas with trigonometry.
    fn reference(
        k: &ElementConstants,
        ux: &[f64],
        uy: &[f64],
        uz: &[f64],
        apc: &[f64],
    ) -> Vec<[f64; 2]> {
        let n_t = ux.len();
        let alpha: Vec<f64> = (0..n_t).map(|n| f64::atan2(-uz[n], ux[n])).collect();
        let dt = 0.5 / k.half_inv_dt;
        let (mut alpha_rate, mut uz_rate) = (vec![0.0; n_t], vec![0.0; n_t]);
        angle_rate(&alpha, dt, &mut alpha_rate);
        first_derivative(uz, dt, &mut uz_rate);
        let [a, b, c] = k.section;
        (0..n_t)
            .map(|n| {
                let s = apc[n] * k.chord_m;
                let q = 0.5 * k.air_density * (ux[n].powi(2) + uy[n].powi(2) + uz[n].powi(2)) * s;
                let (sa, ca) = alpha[n].sin_cos();
                let (l, d) = (
                    q * a * (2.0 * alpha[n]).sin(),
                    q * (b + c * (2.0 * alpha[n]).cos()),
                );
                let m = 0.25 * std::f64::consts::PI * k.air_density * k.chord_m * s;
                [
                    l * sa - d * ca + m * uz[n] * alpha_rate[n],
                    l * ca + d * sa - m * uz_rate[n],
                ]
            })
            .collect()
    }

    #[test]
    fn loads_match_the_trigonometric_reference_including_large_turns() {
        let n_t = 64;
        let k = ElementConstants {
            chord_m: 0.11,
            lever_m: 0.2,
            air_density: 1.225,
            half_inv_dt: 0.5 / 1e-3,
            added_mass: true,
            section: [1.6, 1.135, -1.05],
        };
        // Offsets and rates chosen so the velocity sweeps through more than a
        // full turn in places (turns beyond the series range), plus one time
        // point where the in-plane velocity vanishes.
        let phase = |n: usize| std::f64::consts::TAU * n as f64 / n_t as f64;
        let offset: [Vec<f64>; 3] = [
            (0..n_t).map(|n| 3.0 * phase(n).cos()).collect(),
            (0..n_t).map(|n| 0.5 * phase(n).sin()).collect(),
            (0..n_t)
                .map(|n| 2.0 * (3.0 * phase(n)).sin() - 1.0)
                .collect(),
        ];
        let mut per_lever: [Vec<f64>; 3] = [
            (0..n_t).map(|n| 10.0 * (2.0 * phase(n)).sin()).collect(),
            vec![1.0; n_t],
            (0..n_t).map(|n| -5.0 * phase(n).cos()).collect(),
        ];
        // u = offset + λ per_lever vanishes in-plane at n = 9.
        for axis in [0, 2] {
            per_lever[axis][9] = -offset[axis][9] / k.lever_m;
        }
        let apc: Vec<f64> = (0..n_t)
            .map(|n| 0.01 * (1.0 + 0.3 * phase(n).sin()))
            .collect();
        let u: [Vec<f64>; 3] = std::array::from_fn(|a| {
            (0..n_t)
                .map(|n| offset[a][n] + k.lever_m * per_lever[a][n])
                .collect()
        });
        let want = reference(&k, &u[0], &u[1], &u[2], &apc);
        let mut sums: [Vec<f64>; 4] = std::array::from_fn(|_| vec![f64::NAN; n_t]);
        let mut scratch = vec![f64::NAN; scratch_len(n_t)];
        let [fx, fz, rfx, rfz] = &mut sums;
        accumulate(
            &k,
            &GroupVelocity {
                offset: [&offset[0], &offset[1], &offset[2]],
                per_lever: [&per_lever[0], &per_lever[1], &per_lever[2]],
                area_per_chord: &apc,
            },
            &mut GroupSums {
                fx,
                fz,
                rfx,
                rfz,
                first: true,
            },
            &mut scratch,
        );
        let scale = want.iter().map(|f| f[0].hypot(f[1])).fold(0.0, f64::max);
        for n in 0..n_t {
            for (got, want) in [(fx[n], want[n][0]), (fz[n], want[n][1])] {
                assert!(
                    (got - want).abs() < 1e-12 * scale,
                    "n = {n}: {got} vs {want}"
                );
            }
            assert_eq!(rfx[n], k.lever_m * fx[n]);
            assert_eq!(rfz[n], k.lever_m * fz[n]);
        }
        // The baseline build (the body called directly from this function,
        // which has no target features) gives the same bits as the dispatched
        // one, with and without added mass; adding to existing sums too.
        for added_mass in [true, false] {
            let k = ElementConstants { added_mass, ..k };
            let velocity = GroupVelocity {
                offset: [&offset[0], &offset[1], &offset[2]],
                per_lever: [&per_lever[0], &per_lever[1], &per_lever[2]],
                area_per_chord: &apc,
            };
            let run = |baseline: bool| {
                let mut sums: [Vec<f64>; 4] = std::array::from_fn(|i| vec![0.1 * i as f64; n_t]);
                let mut scratch = vec![f64::NAN; scratch_len(n_t)];
                let [fx, fz, rfx, rfz] = &mut sums;
                let mut group = GroupSums {
                    fx,
                    fz,
                    rfx,
                    rfz,
                    first: false,
                };
                if baseline {
                    accumulate_body(&k, &velocity, &mut group, &mut scratch);
                } else {
                    accumulate(&k, &velocity, &mut group, &mut scratch);
                }
                sums.map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
            };
            assert_eq!(run(true), run(false), "added mass {added_mass}");
        }
    }
}
