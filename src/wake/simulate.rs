//! The time march of [`simulate`] (module docs of [`crate::wake`], thesis
//! §4.4): set up the wingbeat and the release points once ([`Setup`]), then
//! per step release, induce and advect ([`March::step`]), then collect the
//! wake ([`March::finish`]). The march also records the growing wake
//! ([`super::series`]), which only copies its state.

use std::sync::atomic::{AtomicBool, Ordering};

use super::advect::WakeState;
use super::biot_savart::{self, CoreModel, Sources};
use super::series::{self, SeriesRecorder, WakeSeries};
use super::settings::{setting, ReleaseLine, ResolvedSettings, ShedVorticity, WakeSettings};
use super::shedding::{
    default_span_fractions, trailing_circulation, CirculationTable, ReleaseLayout,
};
use super::{BlowUpReason, ModelSummary, RmsGeometry, Wake, WakeError, WakeSnapshot, EXTENDED};
use crate::model::geometry::{Point, WingGeometry};
use crate::model::{
    Bird, EvalOptions, Evaluation, FlightCondition, Histories, Kinematics, Resolution, Variant,
    WingModel,
};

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
/// exceed [`series::MAX_MARKER_STATES`]). The wake is the one [`simulate`]
/// returns, bit for bit.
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

/// Time steps of the march: a flapping wing steps `N_t` times per beat for
/// `beats` beats and releases every `N_t / f_w` steps; a glide steps at
/// `½ r_c / V` (or as set) for six wing lengths of travel (or as set).
struct Clock {
    flapping: bool,
    /// Wingbeat period `T` (s; 0 for a glide).
    period: f64,
    /// Time step `Δt` (s).
    dt: f64,
    /// Steps in all.
    steps: usize,
    /// Steps between releases.
    release_every: usize,
    /// Time points per beat of the model's histories `N_t`.
    n_t: usize,
}

impl Clock {
    fn new(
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
    fn model_index(&self, n: usize) -> usize {
        if self.flapping {
            n % self.n_t
        } else {
            0
        }
    }

    /// The wingbeat phase `t/T` at step `n` (0 for a glide).
    fn phase(&self, n: usize) -> f64 {
        if self.flapping {
            (n % self.n_t) as f64 / self.n_t as f64
        } else {
            0.0
        }
    }

    /// The steps at which the snapshot `phases` of the last beat fall (none for a glide).
    fn snapshot_steps(&self, phases: &[f64], beats: usize) -> Vec<(usize, f64)> {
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
        let resolution = Resolution {
            elements: settings.elements,
            timesteps: if flapping { settings.steps_per_beat } else { 4 },
        };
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

/// The wake as it marches, with the buffers reused every step.
struct March {
    state: WakeState,
    sources: Sources,
    points: Vec<Point>,
    positions: Vec<Point>,
    alphas: Vec<Point>,
    velocities: Vec<Point>,
    trailing: Vec<f64>,
    snapshots: Vec<WakeSnapshot>,
    rms: Vec<RmsGeometry>,
    series: SeriesRecorder,
}

impl March {
    fn new(setup: &Setup) -> March {
        let k = setup.layout.len();
        let clock = &setup.clock;
        let releases = clock.steps / clock.release_every + 1;
        let opportunities = clock.steps.div_ceil(clock.release_every);
        March {
            series: SeriesRecorder::new(
                clock.release_every,
                series::stride(k, opportunities),
                clock.dt,
            ),
            state: WakeState::new(k, setup.settings.shed_vorticity == ShedVorticity::Lattice),
            sources: Sources::with_capacity(setup.core, 4 * k * releases),
            points: Vec::new(),
            positions: Vec::new(),
            alphas: Vec::new(),
            velocities: Vec::new(),
            trailing: vec![0.0; k],
            snapshots: Vec::new(),
            rms: Vec::new(),
        }
    }

    /// Step `n`: the RMS geometry of a finished beat, release (eq 73,
    /// Fig 26), a snapshot if one is due, the induced velocities (eqs
    /// 74–75), the blow-up check and the Euler advection (eq 76).
    fn step(&mut self, setup: &Setup, n: usize, cancel: &AtomicBool) -> Result<(), WakeError> {
        let clock = &setup.clock;
        let t = n as f64 * clock.dt;
        if clock.flapping && n > 0 && n % clock.n_t == 0 {
            self.take_rms(setup, n / clock.n_t - 1, t);
        }
        setup.wing_points(n, &mut self.points);
        match setup.releases_at(n) {
            Some(true) => {
                let strips = setup.table.strips_at(clock.model_index(n));
                trailing_circulation(strips, &mut self.trailing);
                self.state.release(&self.points, &self.trailing, strips, t);
            }
            Some(false) => self.state.skip_release(t),
            None => {}
        }
        self.state.positions(&mut self.positions);
        self.state.strengths(&self.points, &mut self.alphas);
        for &(s, p) in &setup.snapshot_steps {
            if s == n {
                let (markers, shed) = self.state.export(&self.alphas);
                self.snapshots.push(WakeSnapshot {
                    time_s: t,
                    phase: p,
                    markers,
                    shed,
                });
            }
        }
        if self.series.due(n) {
            self.series.record(
                n,
                t,
                clock.phase(n),
                self.state.rows(),
                &self.positions,
                &self.alphas,
            );
        }
        self.induce(cancel)?;
        if let Some(r) = self.state.runaway(&self.velocities, setup.speed_limit) {
            return Err(WakeError::BlowUp {
                step: n,
                time_s: t,
                marker: r.marker,
                filament: r.filament,
                release_time_s: r.release_time_s,
                reason: if r.speed_ms.is_finite() {
                    BlowUpReason::TooFast {
                        speed_ms: r.speed_ms,
                        limit_ms: setup.speed_limit,
                    }
                } else {
                    BlowUpReason::NonFinite
                },
            });
        }
        self.state
            .advance(&self.velocities, [-setup.speed, 0.0, 0.0], clock.dt);
        Ok(())
    }

    /// The velocity every marker induces on every other (both wings).
    fn induce(&mut self, cancel: &AtomicBool) -> Result<(), WakeError> {
        self.state
            .fill_sources(&self.positions, &self.alphas, &mut self.sources);
        self.velocities.resize(self.positions.len(), [0.0; 3]);
        biot_savart::induced_velocities_until(
            &self.sources,
            &self.positions,
            &mut self.velocities,
            cancel,
        )?;
        Ok(())
    }

    /// The RMS geometry of the markers released during beat `beat`, at `time_s`.
    fn take_rms(&mut self, setup: &Setup, beat: usize, time_s: f64) {
        let (period, dt) = (setup.clock.period, setup.clock.dt);
        let previous = self.rms.last().cloned();
        // Half a step of slack: release times are n Δt.
        let from = beat as f64 * period - 0.5 * dt;
        let to = from + period;
        self.rms.push(RmsGeometry::of_beat(
            self.state.live_markers(),
            beat,
            time_s,
            from,
            to,
            setup.speed,
            previous.as_ref(),
        ));
    }

    /// After the last step: a last finiteness check, the last beat's RMS
    /// geometry, the final markers and any snapshot due at the end.
    fn finish(mut self, setup: &Setup) -> Result<(Wake, WakeSeries), WakeError> {
        let clock = &setup.clock;
        let steps = clock.steps;
        let t_end = steps as f64 * clock.dt;
        let still = vec![[0.0; 3]; self.state.len()];
        if let Some(r) = self.state.runaway(&still, f64::INFINITY) {
            return Err(WakeError::BlowUp {
                step: steps,
                time_s: t_end,
                marker: r.marker,
                filament: r.filament,
                release_time_s: r.release_time_s,
                reason: BlowUpReason::NonFinite,
            });
        }
        if clock.flapping {
            self.take_rms(setup, setup.settings.beats - 1, t_end);
        }
        setup.wing_points(steps, &mut self.points);
        self.state.strengths(&self.points, &mut self.alphas);
        self.state.positions(&mut self.positions);
        self.series.record(
            steps,
            t_end,
            clock.phase(steps),
            self.state.rows(),
            &self.positions,
            &self.alphas,
        );
        let (markers, shed) = self.state.export(&self.alphas);
        for &(s, p) in &setup.snapshot_steps {
            if s == steps {
                self.snapshots.push(WakeSnapshot {
                    time_s: t_end,
                    phase: p,
                    markers: markers.clone(),
                    shed: shed.clone(),
                });
            }
        }
        let series = self.series.finish(setup.layout.len(), &markers);
        let wake = Wake {
            markers,
            shed,
            time_s: t_end,
            snapshots: self.snapshots,
            rms: self.rms,
            settings: resolved_settings(setup),
            model: model_summary(setup),
        };
        Ok((wake, series))
    }
}

/// The settings as used.
fn resolved_settings(setup: &Setup) -> ResolvedSettings {
    let clock = &setup.clock;
    ResolvedSettings {
        requested: setup.settings.clone(),
        core: setup.core,
        control_point_span_m: setup.layout.span_m.clone(),
        strip_bounds_m: setup.layout.strip_bounds_m.clone(),
        time_step_s: clock.dt,
        steps: clock.steps,
        release_every: clock.release_every,
        variant: setup.variant,
        flight_speed_ms: setup.speed,
        period_s: clock.period,
        speed_limit_ms: setup.speed_limit,
    }
}

/// What the model said about the wingbeat, and the largest bound circulation.
fn model_summary(setup: &Setup) -> ModelSummary {
    let table = &setup.table;
    let max_bound = (0..table.len())
        .flat_map(|n| table.strips_at(n).iter().map(|g| g.abs()))
        .fold(0.0, f64::max);
    let eval = &setup.eval;
    ModelSummary {
        converged: eval.converged,
        induced_velocity_ms: eval.induced_velocity_ms,
        tip_speed_ms: eval.tip_speed_ms,
        fz_n: eval.fz_n,
        max_bound_circulation_m2_s: max_bound,
    }
}
