//! Velocity and vorticity fields reconstructed from the vortex points
//! (thesis §4.4.3, eq 77).
//!
//! After the simulation the induced velocity is evaluated at a grid of points
//! fixed in body axes on a plane parallel to `y0–z0` at a chosen `x0`
//! (relative to the bird; negative is behind the shoulder), from every vortex
//! element of a wake state (the end of the run or a snapshot at a phase of the
//! last beat). The streamwise vorticity of eq 77,
//!
//! ```text
//! ω_x(y0, z0) = ∂V_z0/∂y0 − ∂V_y0/∂z0
//! ```
//!
//! is formed by second-order central differences of the grid velocity (the
//! thesis's "first order central differencing", eq 39's formula). The
//! velocity is evaluated on a grid one spacing larger on every side, so every
//! output node has a central difference. The velocity is the induced velocity
//! only (no freestream), in body axes.

use serde::{Deserialize, Serialize};

use std::sync::atomic::{AtomicBool, Ordering};

use super::biot_savart::{induced_velocities, induced_velocities_until, CoreModel};
use super::{VortexView, WakeError};
use crate::model::geometry::Point;

/// A rectangular grid on the plane `x0 = x_m`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct FieldPlane {
    /// Streamwise position of the plane in body axes (m).
    pub x_m: f64,
    /// `[y_min, y_max]` (m).
    pub y_range_m: [f64; 2],
    /// `[z_min, z_max]` (m).
    pub z_range_m: [f64; 2],
    /// Nodes along y0 (≥ 2).
    pub ny: usize,
    /// Nodes along z0 (≥ 2).
    pub nz: usize,
}

impl FieldPlane {
    /// A square window of half-width `half_width_m` about the bird's centre
    /// line, `n × n` nodes.
    pub fn centred(x_m: f64, half_width_m: f64, n: usize) -> FieldPlane {
        FieldPlane {
            x_m,
            y_range_m: [-half_width_m, half_width_m],
            z_range_m: [-half_width_m, half_width_m],
            ny: n,
            nz: n,
        }
    }

    fn validate(&self) -> Result<(), WakeError> {
        let bad = |field: &str, value: f64, allowed: &str| WakeError::Setting {
            field: field.into(),
            value,
            allowed: allowed.into(),
        };
        if !self.x_m.is_finite() {
            return Err(bad("field.x_m", self.x_m, "a finite position"));
        }
        for (name, r) in [
            ("field.y_range_m", self.y_range_m),
            ("field.z_range_m", self.z_range_m),
        ] {
            if !(r[0].is_finite() && r[1].is_finite() && r[1] > r[0]) {
                return Err(bad(name, r[1] - r[0], "finite, max > min"));
            }
        }
        for (name, n) in [("field.ny", self.ny), ("field.nz", self.nz)] {
            if !(2..=4096).contains(&n) {
                return Err(bad(name, n as f64, "2 ≤ nodes ≤ 4096"));
            }
        }
        Ok(())
    }

    /// Node spacing `(Δy, Δz)` (m).
    pub fn spacing_m(&self) -> (f64, f64) {
        (
            (self.y_range_m[1] - self.y_range_m[0]) / (self.ny - 1) as f64,
            (self.z_range_m[1] - self.z_range_m[0]) / (self.nz - 1) as f64,
        )
    }
}

/// Velocity and vorticity on a [`FieldPlane`]; node `(iy, iz)` at index
/// `iz * ny + iy` (y fastest).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct FieldGrid {
    /// The plane.
    pub plane: FieldPlane,
    /// Time of the wake state (s).
    pub time_s: f64,
    /// Wingbeat phase of the wake state.
    pub phase: f64,
    /// Node coordinates along y0 (m).
    pub y_m: Vec<f64>,
    /// Node coordinates along z0 (m).
    pub z_m: Vec<f64>,
    /// Induced velocity `[V_x0, V_y0, V_z0]` (m/s).
    pub velocity_ms: Vec<Point>,
    /// Streamwise vorticity `ω_x` (1/s), eq 77.
    pub vorticity_x_per_s: Vec<f64>,
}

impl FieldGrid {
    /// Velocity at node `(iy, iz)`.
    pub fn velocity_at(&self, iy: usize, iz: usize) -> Point {
        self.velocity_ms[iz * self.plane.ny + iy]
    }

    /// Vorticity at node `(iy, iz)`.
    pub fn vorticity_at(&self, iy: usize, iz: usize) -> f64 {
        self.vorticity_x_per_s[iz * self.plane.ny + iy]
    }

    /// `∫∫ ω_x dy dz` over the nodes with `y` in `y_range` (trapezoid rule
    /// over the whole z range) (m²/s).
    pub fn vorticity_integral(&self, y_range: [f64; 2]) -> f64 {
        let (dy, dz) = self.plane.spacing_m();
        let (ny, nz) = (self.plane.ny, self.plane.nz);
        let mut sum = 0.0;
        for iz in 0..nz {
            let wz = if iz == 0 || iz == nz - 1 { 0.5 } else { 1.0 };
            for iy in 0..ny {
                let y = self.y_m[iy];
                if y < y_range[0] || y > y_range[1] {
                    continue;
                }
                let wy = if iy == 0 || iy == ny - 1 { 0.5 } else { 1.0 };
                sum += wy * wz * self.vorticity_at(iy, iz);
            }
        }
        sum * dy * dz
    }
}

/// Induced velocity of the wake's elements at arbitrary points (m/s).
pub fn velocity_at_points(view: VortexView<'_>, core: &CoreModel, points: &[Point]) -> Vec<Point> {
    induced_velocities(&view.sources(*core), points)
}

/// Velocity and streamwise vorticity on `plane` from the elements of a wake
/// state at `time_s`, `phase`.
pub fn plane_field(
    view: VortexView<'_>,
    core: &CoreModel,
    plane: &FieldPlane,
    time_s: f64,
    phase: f64,
) -> Result<FieldGrid, WakeError> {
    plane_field_until(view, core, plane, (time_s, phase), &AtomicBool::new(false))
}

/// As [`plane_field`], stopping with [`WakeError::Cancelled`] once `cancel`
/// is raised (looked at before every block of grid nodes).
fn plane_field_until(
    view: VortexView<'_>,
    core: &CoreModel,
    plane: &FieldPlane,
    (time_s, phase): (f64, f64),
    cancel: &AtomicBool,
) -> Result<FieldGrid, WakeError> {
    plane.validate()?;
    let (ny, nz) = (plane.ny, plane.nz);
    let (dy, dz) = plane.spacing_m();
    let y_m: Vec<f64> = (0..ny)
        .map(|i| plane.y_range_m[0] + i as f64 * dy)
        .collect();
    let z_m: Vec<f64> = (0..nz)
        .map(|i| plane.z_range_m[0] + i as f64 * dz)
        .collect();
    // Padded grid: indices −1 … n.
    let (py, pz) = (ny + 2, nz + 2);
    let mut targets = Vec::with_capacity(py * pz);
    for iz in 0..pz {
        for iy in 0..py {
            targets.push([
                plane.x_m,
                plane.y_range_m[0] + (iy as f64 - 1.0) * dy,
                plane.z_range_m[0] + (iz as f64 - 1.0) * dz,
            ]);
        }
    }
    let mut v = vec![[0.0; 3]; targets.len()];
    induced_velocities_until(&view.sources(*core), &targets, &mut v, cancel)?;
    let at = |iy: usize, iz: usize| v[iz * py + iy];
    let mut velocity_ms = Vec::with_capacity(ny * nz);
    let mut vorticity = Vec::with_capacity(ny * nz);
    for iz in 1..=nz {
        for iy in 1..=ny {
            velocity_ms.push(at(iy, iz));
            let dvz_dy = (at(iy + 1, iz)[2] - at(iy - 1, iz)[2]) / (2.0 * dy);
            let dvy_dz = (at(iy, iz + 1)[1] - at(iy, iz - 1)[1]) / (2.0 * dz);
            vorticity.push(dvz_dy - dvy_dz);
        }
    }
    Ok(FieldGrid {
        plane: *plane,
        time_s,
        phase,
        y_m,
        z_m,
        velocity_ms,
        vorticity_x_per_s: vorticity,
    })
}

impl super::Wake {
    /// Field on `plane` from the wake at the end of the run.
    pub fn field_at_end(&self, plane: &FieldPlane) -> Result<FieldGrid, WakeError> {
        plane_field(
            self.view(),
            &self.core(),
            plane,
            self.time_s,
            self.end_phase(),
        )
    }

    /// Fields on planes at every `x_m` (body axes) with the window of
    /// `template` (its `x_m` is ignored), at every snapshot phase in `phases`
    /// (nearest snapshot), phase-major. A wake without snapshots (a glide:
    /// steady, no phase) gives one grid per plane, of the end state.
    pub fn field_planes(
        &self,
        phases: &[f64],
        x_m: &[f64],
        template: &FieldPlane,
    ) -> Result<Vec<FieldGrid>, WakeError> {
        self.field_planes_until(phases, x_m, template, &AtomicBool::new(false))
    }

    /// As [`Wake::field_planes`](super::Wake::field_planes), stopping with
    /// [`WakeError::Cancelled`] once `cancel` is raised (looked at before
    /// every plane and every block of its nodes).
    pub fn field_planes_until(
        &self,
        phases: &[f64],
        x_m: &[f64],
        template: &FieldPlane,
        cancel: &AtomicBool,
    ) -> Result<Vec<FieldGrid>, WakeError> {
        let plane = |x: f64| FieldPlane {
            x_m: x,
            ..*template
        };
        let at_end = (self.time_s, self.end_phase());
        if self.snapshots.is_empty() {
            if phases.is_empty() {
                return Ok(Vec::new());
            }
            let mut out = Vec::with_capacity(x_m.len());
            for &x in x_m {
                if cancel.load(Ordering::Relaxed) {
                    return Err(WakeError::Cancelled);
                }
                out.push(plane_field_until(
                    self.view(),
                    &self.core(),
                    &plane(x),
                    at_end,
                    cancel,
                )?);
            }
            return Ok(out);
        }
        let mut out = Vec::with_capacity(phases.len() * x_m.len());
        for &phase in phases {
            for &x in x_m {
                if cancel.load(Ordering::Relaxed) {
                    return Err(WakeError::Cancelled);
                }
                let (view, at) = match self.snapshot_near(phase) {
                    Some(s) => (s.view(), (s.time_s, s.phase)),
                    None => (self.view(), at_end),
                };
                out.push(plane_field_until(
                    view,
                    &self.core(),
                    &plane(x),
                    at,
                    cancel,
                )?);
            }
        }
        Ok(out)
    }

    /// The wingbeat phase at the end of the run (0 for a glide).
    fn end_phase(&self) -> f64 {
        if self.settings.period_s > 0.0 {
            (self.time_s / self.settings.period_s).rem_euclid(1.0)
        } else {
            0.0
        }
    }

    /// Field on `plane` from the snapshot nearest `phase` of the last beat
    /// (`None` when there are no snapshots).
    pub fn field_at_phase(
        &self,
        phase: f64,
        plane: &FieldPlane,
    ) -> Option<Result<FieldGrid, WakeError>> {
        self.snapshot_near(phase)
            .map(|s| plane_field(s.view(), &self.core(), plane, s.time_s, s.phase))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wake::{Marker, Wing};

    #[test]
    fn vorticity_of_a_straight_line_vortex_integrates_to_its_circulation() {
        // A long straight filament along x through (y, z) = (0.05, 0.02).
        let gamma = 0.8;
        let n = 4000;
        let (x0, x1) = (-3.0, 3.0);
        let dx = (x1 - x0) / n as f64;
        let markers: Vec<Marker> = (0..n)
            .map(|i| Marker {
                wing: Wing::Left,
                filament: 0,
                release_index: i,
                segment: 0,
                release_time_s: 0.0,
                position: [x0 + (i as f64 + 0.5) * dx, 0.05, 0.02],
                strength: [gamma * dx, 0.0, 0.0],
                circulation_m2_s: gamma,
            })
            .collect();
        let core = CoreModel {
            radius_m: 0.02,
            kernel: crate::wake::VortexKernel::Segment,
        };
        let plane = FieldPlane::centred(0.0, 0.3, 121);
        let f = plane_field(
            VortexView {
                markers: &markers,
                shed: &[],
            },
            &core,
            &plane,
            0.0,
            0.0,
        )
        .unwrap();
        let total = f.vorticity_integral([-1.0, 1.0]);
        // The window (±0.3 m, ≥ 12 core radii) holds all but the tail of the
        // Vatistas vorticity; the filament is long enough to be straight.
        assert!((total - gamma).abs() / gamma < 0.01, "{total}");
        // Peak vorticity near the centre: Γ/(π r_c²) for Vatistas n = 2.
        let peak = f.vorticity_x_per_s.iter().cloned().fold(f64::MIN, f64::max);
        let want = gamma / (std::f64::consts::PI * 0.02f64.powi(2));
        assert!(peak > 0.7 * want && peak < 1.01 * want, "{peak} vs {want}");
    }
}
