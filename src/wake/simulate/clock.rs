//! The clock of the march: the time step, the number of steps, the release
//! stride and where each step falls in the model's wingbeat — for a
//! flapping wing and for a glide.

use crate::model::{Bird, Kinematics};
use crate::wake::settings::{setting, WakeSettings};
use crate::wake::WakeError;

/// Time steps of the march: a flapping wing steps `N_t` times per beat for
/// `beats` beats and releases every `N_t / f_w` steps; a glide steps at
/// `½ r_c / V` (or as set) for six wing lengths of travel (or as set).
pub(super) struct Clock {
    pub(super) flapping: bool,
    /// Wingbeat period `T` (s; 0 for a glide).
    pub(super) period: f64,
    /// Time step `Δt` (s).
    pub(super) dt: f64,
    /// Steps in all.
    pub(super) steps: usize,
    /// Steps between releases.
    pub(super) release_every: usize,
    /// Time points per beat of the model's histories `N_t`.
    pub(super) n_t: usize,
}

impl Clock {
    pub(super) fn new(
        bird: &Bird,
        kinematics: &Kinematics,
        settings: &WakeSettings,
        core_radius: f64,
        speed: f64,
        n_t: usize,
    ) -> Result<Clock, WakeError> {
        if kinematics.frequency_hz > 0.0 {
            let period = 1.0 / kinematics.frequency_hz;
            let per_beat = settings.steps_per_beat;
            return Ok(Clock {
                flapping: true,
                period,
                dt: period / per_beat as f64,
                steps: settings.beats * per_beat,
                release_every: per_beat / settings.releases_per_beat,
                n_t,
            });
        }
        let dt = settings.glide.step_s.unwrap_or(0.5 * core_radius / speed);
        let duration = settings
            .glide
            .duration_s
            .unwrap_or(6.0 * bird.wing_length_m / speed);
        let steps = (duration / dt).round().max(1.0) as usize;
        if steps > 10_000_000 {
            return Err(setting(
                "glide.duration_s",
                duration,
                "at most 10⁷ time steps (duration / step)",
            ));
        }
        Ok(Clock {
            flapping: false,
            period: 0.0,
            dt,
            steps,
            release_every: settings.glide.release_every,
            n_t,
        })
    }

    /// The model's time point at step `n` (0 for a glide: a steady wing).
    pub(super) fn model_index(&self, n: usize) -> usize {
        if self.flapping {
            n % self.n_t
        } else {
            0
        }
    }

    /// The wingbeat phase `t/T` at step `n` (0 for a glide).
    pub(super) fn phase(&self, n: usize) -> f64 {
        if self.flapping {
            (n % self.n_t) as f64 / self.n_t as f64
        } else {
            0.0
        }
    }

    /// The steps at which the snapshot `phases` of the last beat fall (none for a glide).
    pub(super) fn snapshot_steps(&self, phases: &[f64], beats: usize) -> Vec<(usize, f64)> {
        if !self.flapping {
            return Vec::new();
        }
        let n_t = self.n_t as f64;
        phases
            .iter()
            .map(|&p| {
                let s = ((beats - 1) as f64 * n_t + (p * n_t).round()) as usize;
                (s.min(self.steps), p)
            })
            .collect()
    }
}
