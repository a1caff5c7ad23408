//! Wake diagnostics: the RMS wake geometry per beat (thesis §4.4.2, Fig 27)
//! and circulation budgets.
//!
//! # RMS wake geometry
//!
//! The thesis quantifies a wake by "the root mean square of all of the marker
//! locations from a single wingbeat" and calls it converged when it changes by
//! less than 1 % from one beat to the next. Here, at the end of beat `b`
//! (time `(b + 1) T`), over the `M` markers released during beat `b` (both
//! wings; the right wing mirrors the left, so the sums are the left wing's),
//! in body axes (shoulder at the origin):
//!
//! ```text
//! rms_i        = √( (1/M) Σ x_i² )            i = x0, y0, z0
//! rms_radius   = √( (1/M) Σ |x|² )
//! rms_distortion = √( (1/M) Σ |x − (x_release − V (t − t_release) x̂0)|² )
//! ```
//!
//! `rms_distortion` is the displacement of the markers from where the
//! undisturbed stream would have carried them: the part of the geometry the
//! mutual induction creates, and the more sensitive convergence measure.
//! `relative_change` is `|rms_radius − previous| / previous` (none for the
//! first beat).

use serde::{Deserialize, Serialize};

use super::advect::LiveMarker;
use super::{Marker, ShedElement, Wake, Wing};

/// RMS geometry of the markers released in one beat.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct RmsGeometry {
    /// Beat index `b` (0 first).
    pub beat: usize,
    /// Time the geometry was taken, `(b + 1) T` (s).
    pub time_s: f64,
    /// Markers released during the beat (both wings).
    pub markers: usize,
    /// RMS of each coordinate `[x0, y0, z0]` (m).
    pub rms_m: [f64; 3],
    /// RMS distance from the shoulder (m).
    pub rms_radius_m: f64,
    /// RMS displacement from undisturbed convection (m).
    pub rms_distortion_m: f64,
    /// Relative change of `rms_radius_m` from the previous beat.
    pub relative_change: Option<f64>,
}

impl RmsGeometry {
    pub(crate) fn of_beat<'a>(
        markers: impl Iterator<Item = &'a LiveMarker>,
        beat: usize,
        time_s: f64,
        from_s: f64,
        to_s: f64,
        speed_ms: f64,
        previous: Option<&RmsGeometry>,
    ) -> RmsGeometry {
        let mut sum = [0.0; 3];
        let mut distortion = 0.0;
        let mut count = 0usize;
        for m in markers.filter(|m| m.release_time_s >= from_s && m.release_time_s < to_s) {
            let convected = [
                m.release_position[0] - speed_ms * (time_s - m.release_time_s),
                m.release_position[1],
                m.release_position[2],
            ];
            for axis in 0..3 {
                sum[axis] += m.position[axis] * m.position[axis];
                distortion += (m.position[axis] - convected[axis]).powi(2);
            }
            count += 1;
        }
        let inv = if count > 0 { 1.0 / count as f64 } else { 0.0 };
        let rms_m = sum.map(|s| (s * inv).sqrt());
        let rms_radius_m = ((sum[0] + sum[1] + sum[2]) * inv).sqrt();
        RmsGeometry {
            beat,
            time_s,
            markers: 2 * count,
            rms_m,
            rms_radius_m,
            rms_distortion_m: (distortion * inv).sqrt(),
            relative_change: previous
                .filter(|p| p.rms_radius_m > 0.0)
                .map(|p| (rms_radius_m - p.rms_radius_m).abs() / p.rms_radius_m),
        }
    }
}

/// Circulation released by one wing over a time window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct CirculationBudget {
    /// Markers counted.
    pub markers: usize,
    /// `Σ Γ` of the trailing points (m²/s): zero at every release (Fig 26).
    pub trailing_sum_m2_s: f64,
    /// `Σ |Γ|` of the trailing points (m²/s), the scale to compare with.
    pub trailing_abs_m2_s: f64,
    /// `Σ ΔΓ` of the shed elements (m²/s): zero over a periodic beat.
    pub shed_sum_m2_s: f64,
    /// `Σ |ΔΓ|` of the shed elements (m²/s).
    pub shed_abs_m2_s: f64,
}

/// Circulation of `wing`'s markers and shed elements released in
/// `[from_s, to_s)`.
pub fn circulation_budget(
    markers: &[Marker],
    shed: &[ShedElement],
    wing: Wing,
    from_s: f64,
    to_s: f64,
) -> CirculationBudget {
    let inside = |t: f64| t >= from_s && t < to_s;
    let mut b = CirculationBudget {
        markers: 0,
        trailing_sum_m2_s: 0.0,
        trailing_abs_m2_s: 0.0,
        shed_sum_m2_s: 0.0,
        shed_abs_m2_s: 0.0,
    };
    for m in markers
        .iter()
        .filter(|m| m.wing == wing && inside(m.release_time_s))
    {
        b.markers += 1;
        b.trailing_sum_m2_s += m.circulation_m2_s;
        b.trailing_abs_m2_s += m.circulation_m2_s.abs();
    }
    for s in shed
        .iter()
        .filter(|s| s.wing == wing && inside(s.release_time_s))
    {
        b.shed_sum_m2_s += s.circulation_m2_s;
        b.shed_abs_m2_s += s.circulation_m2_s.abs();
    }
    b
}

/// [`circulation_budget`] of beat `beat` of a flapping wake.
pub fn beat_budget(wake: &Wake, wing: Wing, beat: usize) -> CirculationBudget {
    let t = wake.settings.period_s;
    // Half a step of slack so release times computed as n Δt fall inside.
    let half = 0.5 * wake.settings.time_step_s;
    circulation_budget(
        &wake.markers,
        &wake.shed,
        wing,
        beat as f64 * t - half,
        (beat + 1) as f64 * t - half,
    )
}

/// Largest marker distance from the shoulder (m).
pub fn max_radius_m(markers: &[Marker]) -> f64 {
    markers
        .iter()
        .map(|m| {
            let p = m.position;
            (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt()
        })
        .fold(0.0, f64::max)
}
