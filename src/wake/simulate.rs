//! The time march of [`simulate`] (module docs of [`crate::wake`], thesis
//! §4.4): set up the wingbeat and the release points once ([`Setup`]), then
//! per step release, induce and advect ([`March::step`]), then collect the
//! wake ([`March::finish`]). The march also records the growing wake
//! ([`super::series`]), which only copies its state.
//!
//! This file holds the entry points and the [`Setup`]; the clock is
//! `wake/simulate/clock.rs`, the march `wake/simulate/march.rs`.

use std::sync::atomic::{AtomicBool, Ordering};

use super::biot_savart::CoreModel;
use super::cost::MarchSize;
use super::series::WakeSeries;
use super::settings::{setting, ReleaseLine, WakeSettings};
use super::shedding::{default_span_fractions, CirculationTable, ReleaseLayout};
use super::{Wake, WakeError, EXTENDED};
use crate::model::geometry::{Point, WingGeometry};
use crate::model::{
    Bird, EvalOptions, Evaluation, FlightCondition, Histories, Kinematics, Resolution, Variant,
    WingModel,
};

mod clock;
mod march;

use clock::Clock;
use march::March;

/// Simulate the wake of `bird` flying `kinematics` in `condition`.
///
/// `progress(step, total)` is called after every step (from the calling
/// thread). The induced velocities are computed in parallel on the current
/// rayon pool; the result is bit-identical for any number of threads.
///
/// Errors: inputs out of range, and a wake that blows up (a non-finite
/// position or a marker faster than the limit) — reported with the step and
/// the marker, never returned as a result.
pub fn simulate(
    bird: &Bird,
    kinematics: &Kinematics,
    condition: &FlightCondition,
    settings: &WakeSettings,
    progress: &dyn Fn(usize, usize),
) -> Result<Wake, WakeError> {
    let never = AtomicBool::new(false);
    simulate_until(bird, kinematics, condition, settings, progress, &never).map(|(wake, _)| wake)
}

/// [`simulate`], and the wake at every stored step of the march
/// ([`WakeSeries`]: every release period, or fewer frames when that would
/// exceed [`series::MAX_MARKER_STATES`](super::series::MAX_MARKER_STATES)).
/// The wake is the one [`simulate`] returns, bit for bit.
pub fn simulate_series(
    bird: &Bird,
    kinematics: &Kinematics,
    condition: &FlightCondition,
    settings: &WakeSettings,
    progress: &dyn Fn(usize, usize),
) -> Result<(Wake, WakeSeries), WakeError> {
    let never = AtomicBool::new(false);
    simulate_until(bird, kinematics, condition, settings, progress, &never)
}

/// As [`simulate_series`], stopping with [`WakeError::Cancelled`] once
/// `cancel` is raised: it is looked at before every step and, inside a
/// step, before every block of induced velocities, so even a step of a wake
/// of 10⁵ markers stops within microseconds.
pub fn simulate_until(
    bird: &Bird,
    kinematics: &Kinematics,
    condition: &FlightCondition,
    settings: &WakeSettings,
    progress: &dyn Fn(usize, usize),
    cancel: &AtomicBool,
) -> Result<(Wake, WakeSeries), WakeError> {
    let setup = Setup::new(bird, kinematics, condition, settings)?;
    let mut march = March::new(&setup);
    let steps = setup.clock.steps;
    for n in 0..steps {
        if cancel.load(Ordering::Relaxed) {
            return Err(WakeError::Cancelled);
        }
        march.step(&setup, n, cancel)?;
        progress(n + 1, steps);
    }
    march.finish(&setup)
}

/// Everything fixed during the march: the model's wingbeat, the wing's
/// geometry and release points, the circulation table, the core and the clock.
struct Setup<'a> {
    kinematics: &'a Kinematics,
    settings: &'a WakeSettings,
    speed: f64,
    variant: Variant,
    eval: Evaluation,
    geometry: WingGeometry,
    core: CoreModel,
    layout: ReleaseLayout,
    table: CirculationTable,
    clock: Clock,
    /// Chordwise offset of each release point from the quarter chord (m).
    chord_offsets: Vec<f64>,
    /// `(step, phase)` of each snapshot.
    snapshot_steps: Vec<(usize, f64)>,
    /// Blow-up limit on a marker's speed (m/s).
    speed_limit: f64,
}

impl<'a> Setup<'a> {
    fn new(
        bird: &Bird,
        kinematics: &'a Kinematics,
        condition: &FlightCondition,
        settings: &'a WakeSettings,
    ) -> Result<Setup<'a>, WakeError> {
        settings.validate()?;
        kinematics.validate()?;
        condition.validate()?;
        let flapping = kinematics.frequency_hz > 0.0;
        let speed = condition.speed_ms;
        if !flapping && speed <= 0.0 {
            return Err(setting(
                "speed_ms",
                speed,
                "V > 0 for a non-flapping wing (nothing carries its wake away otherwise)",
            ));
        }
        let variant = settings.variant.unwrap_or(if flapping {
            Variant::Full
        } else {
            Variant::NoInduced
        });
        let resolution = model_resolution(settings, flapping);
        let eval = WingModel::new(bird, resolution)?.evaluate(
            kinematics,
            condition,
            &EvalOptions {
                variant,
                histories: true,
                ..EvalOptions::default()
            },
        )?;
        let geometry = WingGeometry::new(bird, resolution)?;
        let core = core_model(settings, &geometry)?;
        let fractions = settings
            .span_fractions
            .clone()
            .unwrap_or_else(|| default_span_fractions(settings.control_points));
        let layout = ReleaseLayout::new(&geometry, &fractions);
        let histories = eval.histories.as_ref().expect("histories were requested");
        let table = CirculationTable::new(histories, &layout, settings.circulation_speed, speed);
        let clock = Clock::new(
            bird,
            kinematics,
            settings,
            core.radius_m,
            speed,
            histories.len(),
        )?;
        let chord_offsets = layout
            .span_m
            .iter()
            .map(|&r| match settings.release_line {
                ReleaseLine::QuarterChord => 0.0,
                ReleaseLine::TrailingEdge => -0.75 * geometry.chord_m(r),
            })
            .collect();
        Ok(Setup {
            kinematics,
            settings,
            speed,
            variant,
            speed_limit: settings.blow_up_factor * speed.max(eval.tip_speed_ms).max(1.0),
            snapshot_steps: clock.snapshot_steps(&settings.snapshot_phases, settings.beats),
            eval,
            geometry,
            core,
            layout,
            table,
            clock,
            chord_offsets,
        })
    }

    fn histories(&self) -> &Histories {
        self.eval
            .histories
            .as_ref()
            .expect("histories were requested")
    }

    /// The release points on the wing at step `n`, into `out`.
    fn wing_points(&self, n: usize, out: &mut Vec<Point>) {
        let o = self
            .geometry
            .orientation_at(self.kinematics, self.clock.phase(n));
        out.clear();
        out.extend(
            self.layout
                .span_m
                .iter()
                .zip(&self.chord_offsets)
                .map(|(&r, &xi)| self.geometry.point(&o, r, xi)),
        );
    }

    /// Whether step `n` releases markers: every `release_every` steps, and
    /// with `release_only_extended` only while the wing is extended.
    fn releases_at(&self, n: usize) -> Option<bool> {
        if n % self.clock.release_every != 0 {
            return None;
        }
        let extended = self.histories().extension[self.clock.model_index(n)] > EXTENDED;
        Some(!self.settings.release_only_extended || extended)
    }
}

/// The model's resolution for the wake: `N_t = steps_per_beat` time points
/// for a flapping wing, four for a steady one.
fn model_resolution(settings: &WakeSettings, flapping: bool) -> Resolution {
    Resolution {
        elements: settings.elements,
        timesteps: if flapping { settings.steps_per_beat } else { 4 },
    }
}

/// The size of the march [`simulate`] would run for these inputs — its
/// steps, release stride and model time points — without running anything
/// but the wing's geometry (for [`super::cost::WakeCost`]).
pub fn march_size(
    bird: &Bird,
    kinematics: &Kinematics,
    condition: &FlightCondition,
    settings: &WakeSettings,
) -> Result<MarchSize, WakeError> {
    settings.validate()?;
    let resolution = model_resolution(settings, kinematics.frequency_hz > 0.0);
    let geometry = WingGeometry::new(bird, resolution)?;
    let core = core_model(settings, &geometry)?;
    let clock = Clock::new(
        bird,
        kinematics,
        settings,
        core.radius_m,
        condition.speed_ms,
        resolution.timesteps,
    )?;
    Ok(MarchSize {
        steps: clock.steps,
        release_every: clock.release_every,
        model_points: resolution.timesteps,
    })
}

/// The vortex core: the settings' radius, at least ¼ of the mean chord
/// (thesis §4.4.2; smaller is refused).
fn core_model(settings: &WakeSettings, geometry: &WingGeometry) -> Result<CoreModel, WakeError> {
    let min_core = super::settings::minimum_core_radius_m(geometry);
    let core_radius = settings.core_radius_m.unwrap_or(min_core);
    if core_radius < min_core * (1.0 - 1e-12) {
        return Err(setting(
            "core_radius_m",
            core_radius,
            &format!("r_c ≥ ¼ mean chord = {min_core:.6} m (thesis §4.4.2)"),
        ));
    }
    Ok(CoreModel {
        radius_m: core_radius,
        kernel: settings.kernel,
    })
}
