//! The wake as it grows: the modelled wing's markers at regular steps of the
//! march, for a time series that ParaView and PyVista play
//! (docs/formats.md#wake-series).
//!
//! # What a frame holds, and when
//!
//! A frame is taken where a snapshot is ([`super::WakeSnapshot`]): after the
//! release of its step and before the advection, at `t = n Δt`. Frames fall
//! on release opportunities, every `s` of them (`s · N_t/f_w` steps for a
//! flapping wing, `s ·` `glide.release_every` steps for a glide), from step
//! 0, plus one at the end of the run (the final wake). The stride `s` is 1
//! — every release period — unless that would store more than
//! [`MAX_MARKER_STATES`] marker states, when it is the smallest stride that
//! stays within it ([`stride`]).
//!
//! Only the left wing's trailing markers are stored (the right wing is their
//! mirror image, [`super::Marker::mirrored`]; shed lattice elements are not
//! part of the series). A frame of `rows` release rows holds, per filament,
//! its first `rows` markers: marker `(k, j)` is the `j`-th release of
//! filament `k`, whose release time, segment and circulation never change and
//! are stored once for the whole series.
//!
//! # Size
//!
//! A marker state is a position and a strength, six numbers, about 130 bytes
//! of compact JSON; a series is at most [`MAX_MARKER_STATES`] = 16 384 of
//! them, about 2.2 MB per wake case. The default pigeon cruise (K = 8,
//! f_w = 20, 3 beats: 61 frames, 15 120 states) stores 2.0 MB.
//!
//! Recording only copies the state: the wake's numbers are those of a run
//! without it, bit for bit.

use serde::{Deserialize, Serialize};

use super::{Marker, Wing};
use crate::model::geometry::Point;

/// The most left-wing marker states a series stores (about 2.2 MB of JSON).
pub const MAX_MARKER_STATES: usize = 16_384;

/// The wake at every stored step of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct WakeSeries {
    /// Steps between frames (the last frame, at the end, may be closer).
    pub every_steps: usize,
    /// Time between frames (s).
    pub interval_s: f64,
    /// Trailing filaments per wing `K`.
    pub filaments: usize,
    /// Release time of each release row (s), over the whole run.
    pub release_time_s: Vec<f64>,
    /// Filament segment of each release row.
    pub segment: Vec<usize>,
    /// Circulation of every left-wing marker (m²/s), filament-major:
    /// marker `(k, j)` at `k · rows + j` with `rows` = `release_time_s.len()`.
    pub circulation_m2_s: Vec<f64>,
    /// The frames, oldest first.
    pub frames: Vec<WakeFrame>,
}

/// The left wing's markers at one step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct WakeFrame {
    /// Step of the march (0-based).
    pub step: usize,
    /// Time since the start (s).
    pub time_s: f64,
    /// Wingbeat phase `t/T` modulo 1 (0 for a glide).
    pub phase: f64,
    /// Release rows so far: each filament's first `rows` markers.
    pub rows: usize,
    /// Positions (m), filament-major, oldest first.
    pub position_m: Vec<Point>,
    /// Vector strengths `α = Γ dl` (m³/s), in the same order.
    pub strength_m3_s: Vec<Point>,
}

/// The stride `s` (in release opportunities) between frames of a run of
/// `releases` release opportunities with `filaments` markers each: the
/// smallest `s ≥ 1` for which frames at releases `0, s, 2s, …` and one at
/// the end hold at most [`MAX_MARKER_STATES`] marker states (each frame at
/// most the rows released so far), or the number of releases when even one
/// frame and the end exceed it.
pub fn stride(filaments: usize, releases: usize) -> usize {
    let releases_max = releases.max(1);
    if (releases_max + 1) * filaments > MAX_MARKER_STATES {
        return releases_max;
    }
    let states = |s: usize| -> usize {
        let during: usize = (0..releases).step_by(s).map(|m| (m + 1) * filaments).sum();
        during + releases * filaments
    };
    (1..=releases_max)
        .find(|&s| states(s) <= MAX_MARKER_STATES)
        .unwrap_or(releases_max)
}

impl WakeSeries {
    /// The number of release rows at the end of the run.
    pub fn rows(&self) -> usize {
        self.release_time_s.len()
    }

    /// The markers of both wings in `frame` (left then right; filament-major,
    /// oldest first), as [`super::Wake::markers`] lists them.
    pub fn markers(&self, frame: &WakeFrame) -> Vec<Marker> {
        let total = self.rows();
        let mut left = Vec::with_capacity(frame.position_m.len());
        for k in 0..self.filaments {
            for j in 0..frame.rows {
                let i = k * frame.rows + j;
                left.push(Marker {
                    wing: Wing::Left,
                    filament: k,
                    release_index: j,
                    segment: self.segment[j],
                    release_time_s: self.release_time_s[j],
                    position: frame.position_m[i],
                    strength: frame.strength_m3_s[i],
                    circulation_m2_s: self.circulation_m2_s[k * total + j],
                });
            }
        }
        let right: Vec<Marker> = left.iter().map(Marker::mirrored).collect();
        left.extend(right);
        left
    }

    /// Marker states stored (left wing).
    pub fn marker_states(&self) -> usize {
        self.frames.iter().map(|f| f.position_m.len()).sum()
    }
}

/// Collects the frames during the march ([`super::simulate`]'s recorder).
#[derive(Debug, Clone)]
pub(crate) struct SeriesRecorder {
    every_steps: usize,
    interval_s: f64,
    frames: Vec<WakeFrame>,
}

impl SeriesRecorder {
    /// A frame every `stride` release opportunities of `release_every` steps
    /// of `dt` seconds.
    pub(crate) fn new(release_every: usize, stride: usize, dt: f64) -> SeriesRecorder {
        let every_steps = release_every * stride;
        SeriesRecorder {
            every_steps,
            interval_s: every_steps as f64 * dt,
            frames: Vec::new(),
        }
    }

    /// Whether step `n` (before the end) takes a frame.
    pub(crate) fn due(&self, n: usize) -> bool {
        n % self.every_steps == 0
    }

    /// Records the left wing at step `n`: `rows` release rows, the positions
    /// and strengths in filament-major order.
    pub(crate) fn record(
        &mut self,
        step: usize,
        time_s: f64,
        phase: f64,
        rows: usize,
        positions: &[Point],
        strengths: &[Point],
    ) {
        self.frames.push(WakeFrame {
            step,
            time_s,
            phase,
            rows,
            position_m: positions.to_vec(),
            strength_m3_s: strengths.to_vec(),
        });
    }

    /// The series, with the release rows' and markers' fixed attributes from
    /// the final `markers` (both wings, left first, filament-major).
    pub(crate) fn finish(self, filaments: usize, markers: &[Marker]) -> WakeSeries {
        let left: Vec<&Marker> = markers.iter().filter(|m| m.wing == Wing::Left).collect();
        let rows = left.len() / filaments.max(1);
        WakeSeries {
            every_steps: self.every_steps,
            interval_s: self.interval_s,
            filaments,
            release_time_s: left[..rows].iter().map(|m| m.release_time_s).collect(),
            segment: left[..rows].iter().map(|m| m.segment).collect(),
            circulation_m2_s: left.iter().map(|m| m.circulation_m2_s).collect(),
            frames: self.frames,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_cruise_keeps_every_release_and_long_runs_thin_out() {
        // K = 8, f_w = 20, 3 beats: 60 releases, 8 (1 + … + 60) + 8 · 60 states.
        assert_eq!(stride(8, 60), 1);
        let states = |k: usize, r: usize, s: usize| -> usize {
            (0..r).step_by(s).map(|m| (m + 1) * k).sum::<usize>() + r * k
        };
        assert_eq!(states(8, 60, 1), 15_120);
        // 40 releases per beat: 120 releases would store 59 040 states.
        let s = stride(8, 120);
        assert!(s > 1 && states(8, 120, s) <= MAX_MARKER_STATES);
        assert!(states(8, 120, s - 1) > MAX_MARKER_STATES);
        // A run too long for even one frame and the end keeps those two.
        assert_eq!(stride(256, 100), 100);
    }
}
