//! The Lagrangian state of the free wake and its Euler step (thesis eqs 72, 76).
//!
//! Only the modelled (left) wing's points are stored; the right wing is their
//! mirror image `y0 → −y0` (positions `(x, −y, z)`, vortex strengths — axial
//! vectors — `(−α_x, α_y, −α_z)`). The velocity of every left point is
//! induced by the points of both wings; the right points move as the mirror,
//! which keeps the wake exactly symmetric and halves the work.
//!
//! Axes are the body axes (freestream axes with the shoulder at the origin):
//! the air streams past the bird at `−V∞ x̂0`, so a point moves with
//! `dx/dt = −V∞ x̂0 + v_induced` and the Euler step is
//! `x(t + Δt) = x(t) + (−V∞ x̂0 + v(t)) Δt` (eq 76).
//!
//! # Filament tangents
//!
//! A vortex point's vector strength is `α = Γ dl` with `dl = ½(x_next − x_prev)`
//! along its filament (older → newer), where `x_prev` is the next older point
//! of the same filament segment (or the point itself at the segment's start)
//! and `x_next` the next newer point, or — for the newest point of a filament
//! that is still being released — the control point on the wing now (the
//! filament stays attached to the wing), or the point itself at the end of a
//! closed segment. `dl` is recomputed from the current positions at every
//! step, so the strengths stretch and turn with the wake while every point
//! keeps the circulation it was released with (Kelvin).

use super::biot_savart::Sources;
use super::{Marker, ShedElement, Wing};
use crate::model::geometry::{mirror, Point};

/// One vortex point of the left wing.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LiveMarker {
    pub(crate) position: Point,
    pub(crate) release_position: Point,
    pub(crate) circulation: f64,
    pub(crate) release_time_s: f64,
    pub(crate) segment: usize,
}

/// A spanwise shed element of strip `strip` between rows `rows[0]` and `rows[1]`
/// (equal for the start or end of a segment).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ShedRecord {
    pub(crate) strip: usize,
    pub(crate) rows: [usize; 2],
    pub(crate) circulation: f64,
    pub(crate) release_time_s: f64,
}

/// The free wake of the left wing.
#[derive(Debug, Clone)]
pub(crate) struct WakeState {
    /// `K` filaments, each ordered by release (oldest first); every filament
    /// has one point per row.
    filaments: Vec<Vec<LiveMarker>>,
    rows: usize,
    open: bool,
    segment: usize,
    lattice: bool,
    last_strips: Vec<f64>,
    shed: Vec<ShedRecord>,
}

/// A marker that moved too fast or left the reals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Runaway {
    pub(crate) marker: usize,
    pub(crate) filament: usize,
    pub(crate) release_time_s: f64,
    pub(crate) speed_ms: f64,
}

impl WakeState {
    pub(crate) fn new(control_points: usize, lattice: bool) -> WakeState {
        WakeState {
            filaments: vec![Vec::new(); control_points],
            rows: 0,
            open: false,
            segment: 0,
            lattice,
            last_strips: Vec::new(),
            shed: Vec::new(),
        }
    }

    /// Release rows so far (every filament has one point per row).
    pub(crate) fn rows(&self) -> usize {
        self.rows
    }

    /// Number of left-wing vortex points.
    pub(crate) fn len(&self) -> usize {
        self.filaments.len() * self.rows
    }

    /// Release one row of points at the control points `points` with the
    /// trailing circulations `trailing`; `strips` are the strip circulations now.
    pub(crate) fn release(
        &mut self,
        points: &[Point],
        trailing: &[f64],
        strips: &[f64],
        time_s: f64,
    ) {
        let starting = !self.open;
        if starting && self.rows > 0 {
            self.segment += 1;
        }
        for ((f, p), g) in self.filaments.iter_mut().zip(points).zip(trailing) {
            f.push(LiveMarker {
                position: *p,
                release_position: *p,
                circulation: *g,
                release_time_s: time_s,
                segment: self.segment,
            });
        }
        let row = self.rows;
        if self.lattice {
            for (i, &g) in strips.iter().enumerate() {
                let (rows, circulation) = if starting {
                    ([row, row], g)
                } else {
                    ([row - 1, row], g - self.last_strips[i])
                };
                self.shed.push(ShedRecord {
                    strip: i,
                    rows,
                    circulation,
                    release_time_s: time_s,
                });
            }
        }
        self.last_strips = strips.to_vec();
        self.rows += 1;
        self.open = true;
    }

    /// A release opportunity passes without a release: the open segment ends
    /// (with a stopping vortex in lattice mode).
    pub(crate) fn skip_release(&mut self, time_s: f64) {
        if self.open {
            if self.lattice && self.rows > 0 {
                let row = self.rows - 1;
                for (i, &g) in self.last_strips.iter().enumerate() {
                    self.shed.push(ShedRecord {
                        strip: i,
                        rows: [row, row],
                        circulation: -g,
                        release_time_s: time_s,
                    });
                }
            }
            self.open = false;
        }
    }

    /// Current positions, filament-major, oldest first.
    pub(crate) fn positions(&self, out: &mut Vec<Point>) {
        out.clear();
        for f in &self.filaments {
            out.extend(f.iter().map(|m| m.position));
        }
    }

    /// Vector strengths `α = Γ dl` of the left points (same order as
    /// [`positions`](Self::positions)); `wing_points` are the control points now.
    pub(crate) fn strengths(&self, wing_points: &[Point], out: &mut Vec<Point>) {
        out.clear();
        for (f, wing) in self.filaments.iter().zip(wing_points) {
            let n = f.len();
            for j in 0..n {
                let m = &f[j];
                let prev = if j > 0 && f[j - 1].segment == m.segment {
                    f[j - 1].position
                } else {
                    m.position
                };
                let next = if j + 1 < n && f[j + 1].segment == m.segment {
                    f[j + 1].position
                } else if j + 1 == n && self.open {
                    *wing
                } else {
                    m.position
                };
                let g = 0.5 * m.circulation;
                out.push([
                    g * (next[0] - prev[0]),
                    g * (next[1] - prev[1]),
                    g * (next[2] - prev[2]),
                ]);
            }
        }
    }

    /// Position and vector strength of every left-wing shed element.
    pub(crate) fn shed_elements(&self) -> impl Iterator<Item = (ShedRecord, Point, Point)> + '_ {
        self.shed.iter().map(move |s| {
            let (a, b) = (&self.filaments[s.strip], &self.filaments[s.strip + 1]);
            let mut pos = [0.0; 3];
            let mut edge = [0.0; 3];
            for axis in 0..3 {
                let (a0, a1) = (a[s.rows[0]].position[axis], a[s.rows[1]].position[axis]);
                let (b0, b1) = (b[s.rows[0]].position[axis], b[s.rows[1]].position[axis]);
                pos[axis] = 0.25 * (a0 + a1 + b0 + b1);
                edge[axis] = 0.5 * s.circulation * ((b0 - a0) + (b1 - a1));
            }
            (*s, pos, edge)
        })
    }

    /// All vortex elements of both wings as Biot–Savart sources: left points,
    /// right points, then the left and right shed elements. `positions` and
    /// `alphas` are the left points' (in [`positions`](Self::positions) order).
    pub(crate) fn fill_sources(
        &self,
        positions: &[Point],
        alphas: &[Point],
        sources: &mut Sources,
    ) {
        sources.clear();
        let circulations = || self.filaments.iter().flatten().map(|m| m.circulation);
        for ((p, a), g) in positions.iter().zip(alphas).zip(circulations()) {
            sources.push(*p, *a, g);
        }
        for ((p, a), g) in positions.iter().zip(alphas).zip(circulations()) {
            sources.push(mirror(*p), mirror_axial(*a), -g);
        }
        if self.lattice {
            let shed: Vec<(ShedRecord, Point, Point)> = self.shed_elements().collect();
            for (r, p, a) in &shed {
                sources.push(*p, *a, r.circulation);
            }
            for (r, p, a) in &shed {
                sources.push(mirror(*p), mirror_axial(*a), -r.circulation);
            }
        }
    }

    /// The first point whose induced velocity is non-finite or faster than
    /// `limit_ms`, if any.
    pub(crate) fn runaway(&self, velocities: &[Point], limit_ms: f64) -> Option<Runaway> {
        let mut index = 0;
        for (k, f) in self.filaments.iter().enumerate() {
            for m in f {
                let v = velocities[index];
                let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                let bad_position = !m.position.iter().all(|x| x.is_finite());
                if bad_position || !speed.is_finite() || speed > limit_ms {
                    return Some(Runaway {
                        marker: index,
                        filament: k,
                        release_time_s: m.release_time_s,
                        speed_ms: speed,
                    });
                }
                index += 1;
            }
        }
        None
    }

    /// Euler step (eq 76) with the stream `freestream` (body axes) and the
    /// induced `velocities` (same order as the positions).
    pub(crate) fn advance(&mut self, velocities: &[Point], freestream: Point, dt: f64) {
        let mut index = 0;
        for f in &mut self.filaments {
            for m in f.iter_mut() {
                let v = velocities[index];
                for axis in 0..3 {
                    m.position[axis] += (freestream[axis] + v[axis]) * dt;
                }
                index += 1;
            }
        }
    }

    /// Left-wing points with their release times and positions.
    pub(crate) fn live_markers(&self) -> impl Iterator<Item = &LiveMarker> {
        self.filaments.iter().flatten()
    }

    /// Output markers of both wings (left then right; filament-major, oldest
    /// first) and shed elements, with the strengths `alphas` of the left points.
    pub(crate) fn export(&self, alphas: &[Point]) -> (Vec<Marker>, Vec<ShedElement>) {
        let mut left = Vec::with_capacity(self.len());
        let mut index = 0;
        for (k, f) in self.filaments.iter().enumerate() {
            for (j, m) in f.iter().enumerate() {
                left.push(Marker {
                    wing: Wing::Left,
                    filament: k,
                    release_index: j,
                    segment: m.segment,
                    release_time_s: m.release_time_s,
                    position: m.position,
                    strength: alphas[index],
                    circulation_m2_s: m.circulation,
                });
                index += 1;
            }
        }
        let right: Vec<Marker> = left.iter().map(Marker::mirrored).collect();
        let mut markers = left;
        markers.extend(right);
        let mut shed: Vec<ShedElement> = self
            .shed_elements()
            .map(|(s, p, a)| ShedElement {
                wing: Wing::Left,
                strip: s.strip,
                rows: s.rows,
                release_time_s: s.release_time_s,
                position: p,
                strength: a,
                circulation_m2_s: s.circulation,
            })
            .collect();
        let right_shed: Vec<ShedElement> = shed.iter().map(ShedElement::mirrored).collect();
        shed.extend(right_shed);
        (markers, shed)
    }
}

/// Mirror an axial vector (a vortex strength) in the plane `y0 = 0`.
pub(crate) fn mirror_axial(a: Point) -> Point {
    [-a[0], a[1], -a[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state_with_rows(rows: usize) -> WakeState {
        let mut s = WakeState::new(3, true);
        for r in 0..rows {
            // Older rows further downstream: row r at x = r − (rows − 1).
            let x = r as f64 - (rows as f64 - 1.0);
            let pts = [[x, 0.1, 0.0], [x, 0.2, 0.0], [x, 0.3, 0.0]];
            let strips = [1.0 + r as f64, 0.5];
            let mut t = [0.0; 3];
            super::super::shedding::trailing_circulation(&strips, &mut t);
            s.release(&pts, &t, &strips, r as f64);
        }
        s
    }

    #[test]
    fn tangents_follow_the_filament_to_the_wing() {
        let s = state_with_rows(3);
        let wing = [[0.5, 0.1, 0.0], [0.5, 0.2, 0.0], [0.5, 0.3, 0.0]];
        let mut a = Vec::new();
        s.strengths(&wing, &mut a);
        // Filament 2 (tip) carries +0.5 at every row; rows at x = −2, −1, 0.
        let tip = &a[6..9];
        assert_eq!(tip[0], [0.5 * 0.5 * 1.0, 0.0, 0.0]); // ½(x1 − x0) = ½
        assert_eq!(tip[1], [0.5 * 0.5 * 2.0, 0.0, 0.0]); // ½(x2 − x0) = 1
        assert_eq!(tip[2], [0.5 * 0.5 * 1.5, 0.0, 0.0]); // ½(wing − x1) = 0.75
    }

    #[test]
    fn lattice_shed_changes_sum_to_the_last_bound_circulation() {
        let mut s = state_with_rows(4);
        let strip0: f64 = s
            .shed
            .iter()
            .filter(|r| r.strip == 0)
            .map(|r| r.circulation)
            .sum();
        assert!((strip0 - 4.0).abs() < 1e-15, "start 1 + three changes of 1");
        s.skip_release(4.0);
        let total: f64 = s.shed.iter().map(|r| r.circulation).sum();
        assert!(
            total.abs() < 1e-15,
            "a closed segment sheds no net circulation"
        );
        let mut sources = Sources::new(crate::wake::CoreModel {
            radius_m: 0.01,
            kernel: crate::wake::VortexKernel::Segment,
        });
        let mut pos = Vec::new();
        let mut a = Vec::new();
        s.positions(&mut pos);
        s.strengths(&[[0.0; 3]; 3], &mut a);
        s.fill_sources(&pos, &a, &mut sources);
        assert_eq!(sources.len(), 2 * 12 + 2 * s.shed.len());
    }

    #[test]
    fn mirrored_strengths_are_axial() {
        // A vortex along +x at y > 0 mirrors to one along −x at y < 0.
        assert_eq!(mirror_axial([1.0, 2.0, 3.0]), [-1.0, 2.0, -3.0]);
    }
}
