//! The march itself ([`March`]): per step release, snapshot, record,
//! induce, check for a blow-up and advect; after the last step collect the
//! wake with the settings as used and the model's summary.

use std::sync::atomic::AtomicBool;

use super::Setup;
use crate::model::geometry::Point;
use crate::wake::advect::WakeState;
use crate::wake::biot_savart::{self, Sources};
use crate::wake::series::{self, SeriesRecorder, WakeSeries};
use crate::wake::settings::{ResolvedSettings, ShedVorticity};
use crate::wake::shedding::trailing_circulation;
use crate::wake::{BlowUpReason, ModelSummary, RmsGeometry, Wake, WakeError, WakeSnapshot};

/// The wake as it marches, with the buffers reused every step.
pub(super) struct March {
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
    pub(super) fn new(setup: &Setup) -> March {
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
    pub(super) fn step(
        &mut self,
        setup: &Setup,
        n: usize,
        cancel: &AtomicBool,
    ) -> Result<(), WakeError> {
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
    pub(super) fn finish(mut self, setup: &Setup) -> Result<(Wake, WakeSeries), WakeError> {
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
