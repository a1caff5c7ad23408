//! Paths and pictures of one wingbeat: the path of any wing point, the
//! wing's postures at `n` instants and the wingtip and wrist paths, with a downstroke / upstroke flag per instant.
//! Pure geometry from the kinematics (eqs 11–13, 37, 69–71); no physics.
//!
//! Instants are `p_i = i/n`, `i = 0…n−1` (periodic, no repeated end point;
//! `p = 0` is the top of the stroke). With the downstroke ratio `T_d` the
//! downstroke is `p < T_d` (φ falls from Φ to −Φ) and the upstroke the rest.
//! A non-flapping wing (`f = 0`) is [`Stroke::Held`] at every instant and does
//! not move (all instants are at `t = 0`).

use serde::Serialize;

use super::{phase_of_time, time_of_phase, PathFrame, Point, WingGeometry, WingPose};
use crate::model::kinematics::Kinematics;

/// Which half of the wingbeat an instant belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Stroke {
    /// `p < T_d`: the wing moves down (φ decreasing).
    Downstroke,
    /// `p ≥ T_d`: the wing moves up (φ increasing).
    Upstroke,
    /// A non-flapping wing (`f = 0`).
    Held,
}

impl Stroke {
    /// The half-stroke at phase `p` (eqs 69–71 with the phase transform of
    /// docs/model.md#kinematics-and-phases: the downstroke ends at `p = T_d`).
    pub fn at(kinematics: &Kinematics, phase: f64) -> Stroke {
        if kinematics.frequency_hz <= 0.0 {
            Stroke::Held
        } else if phase < kinematics.downstroke_ratio {
            Stroke::Downstroke
        } else {
            Stroke::Upstroke
        }
    }

    /// Lower-case name (`downstroke`, `upstroke`, `held`).
    pub fn name(self) -> &'static str {
        match self {
            Stroke::Downstroke => "downstroke",
            Stroke::Upstroke => "upstroke",
            Stroke::Held => "held",
        }
    }
}

/// The wing's outline at one instant of the beat.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Posture {
    /// Number of the instant, `0…n−1`.
    pub index: usize,
    /// Half-stroke of the instant.
    pub stroke: Stroke,
    /// The wing, with stations at the element boundaries `0, Δr, …, l*`
    /// and the wrist.
    pub pose: WingPose,
}

impl Posture {
    /// The closed outline: leading edge root → tip, then trailing edge
    /// tip → root, back to the first point.
    pub fn outline(&self) -> Vec<Point> {
        let st = &self.pose.stations;
        let mut out: Vec<Point> = st.iter().map(|s| s.leading_edge).collect();
        out.extend(st.iter().rev().map(|s| s.trailing_edge));
        if let Some(&first) = out.first() {
            out.push(first);
        }
        out
    }
}

/// One sample of the tip and wrist paths.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct PathSample {
    /// Wingbeat phase `t/T`.
    pub phase: f64,
    /// Time (s).
    pub time_s: f64,
    /// Half-stroke of the sample.
    pub stroke: Stroke,
    /// Wingtip (span `l*` on the quarter-chord line) (m).
    pub tip: Point,
    /// Wrist (span `w`) (m).
    pub wrist: Point,
    /// Shoulder (the origin in body axes) (m).
    pub shoulder: Point,
}

impl WingGeometry {
    /// Stations of a picture outline: the element boundaries `0, Δr, …, l*`
    /// and the wrist `w`, where the hand folds (eq 37), in span order.
    pub fn outline_stations_m(&self) -> Vec<f64> {
        let n = self.elements().len();
        let width = self.elements().width_m;
        let w = self.wrist_m();
        let mut stations: Vec<f64> = (0..=n).map(|j| j as f64 * width).collect();
        if stations
            .iter()
            .all(|r| (r - w).abs() > 1e-12 * self.wing_length_m())
        {
            let at = stations.partition_point(|&r| r < w);
            stations.insert(at, w);
        }
        stations
    }

    /// The wing's outline at `n` instants `p_i = i/n` of the beat, in
    /// `frame`, with stations at [`Self::outline_stations_m`].
    pub fn postures(&self, kinematics: &Kinematics, n: usize, frame: PathFrame) -> Vec<Posture> {
        let stations = self.outline_stations_m();
        (0..n)
            .map(|index| {
                let phase = index as f64 / n as f64;
                Posture {
                    index,
                    stroke: Stroke::at(kinematics, phase),
                    pose: self.pose(kinematics, phase, &stations, frame),
                }
            })
            .collect()
    }

    /// The wingtip and wrist paths over one beat at `n` instants
    /// `p_i = i/n`, in `frame`.
    pub fn paths(&self, kinematics: &Kinematics, n: usize, frame: PathFrame) -> Vec<PathSample> {
        (0..n)
            .map(|i| {
                let phase = i as f64 / n as f64;
                let pose = self.pose(kinematics, phase, &[], frame);
                PathSample {
                    phase,
                    time_s: pose.time_s,
                    stroke: Stroke::at(kinematics, phase),
                    tip: pose.tip,
                    wrist: pose.wrist,
                    shoulder: pose.shoulder,
                }
            })
            .collect()
    }
}

/// One sample of a point's path.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct PathPoint {
    /// Wingbeat phase `t/T` in `[0, 1)`.
    pub phase: f64,
    /// Time (s).
    pub time_s: f64,
    /// Position (m).
    pub position: Point,
}

impl WingGeometry {
    /// Path of the point at span `r`, chordwise offset `ξ`, over one beat at
    /// `samples` phases `p_n = n/samples` (no repeated end point, the model's
    /// time points when `samples = N_t`), in `frame`.
    pub fn beat_path(
        &self,
        kinematics: &Kinematics,
        span_m: f64,
        chord_offset_m: f64,
        samples: usize,
        frame: PathFrame,
    ) -> Vec<PathPoint> {
        (0..samples)
            .map(|n| {
                let phase = n as f64 / samples as f64;
                let o = self.orientation_at(kinematics, phase);
                let time_s = time_of_phase(kinematics, phase);
                PathPoint {
                    phase,
                    time_s,
                    position: frame.apply(self.point(&o, span_m, chord_offset_m), time_s),
                }
            })
            .collect()
    }

    /// Path of the point at span `r`, chordwise offset `ξ` at arbitrary times
    /// (s; phase `f t` modulo 1), in `frame`. For a non-flapping wing the
    /// point is fixed in body axes.
    pub fn path_at_times(
        &self,
        kinematics: &Kinematics,
        span_m: f64,
        chord_offset_m: f64,
        times_s: &[f64],
        frame: PathFrame,
    ) -> Vec<PathPoint> {
        times_s
            .iter()
            .map(|&t| {
                let phase = phase_of_time(kinematics, t);
                let o = self.orientation_at(kinematics, phase);
                PathPoint {
                    phase,
                    time_s: t,
                    position: frame.apply(self.point(&o, span_m, chord_offset_m), t),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Bird, Resolution};

    fn geometry() -> (Bird, WingGeometry) {
        let bird = Bird::pigeon();
        let g = WingGeometry::new(&bird, Resolution::default()).unwrap();
        (bird, g)
    }

    fn cruise(td: f64) -> Kinematics {
        Kinematics {
            frequency_hz: 9.15,
            elevation_deg: 55.0,
            pronation_deg: 17.2,
            stroke_plane_deg: -15.5,
            extension: 0.37,
            downstroke_ratio: td,
        }
    }

    #[test]
    fn downstroke_is_where_elevation_falls() {
        let (_, g) = geometry();
        for td in [0.3, 0.5, 0.7] {
            let k = cruise(td);
            let postures = g.postures(&k, 40, PathFrame::Body);
            for (a, b) in postures.iter().zip(postures.iter().skip(1)) {
                let falling = b.pose.elevation_deg < a.pose.elevation_deg;
                // Flag of the interval's start; the turn at p = T_d is excluded.
                if (b.pose.phase - td).abs() > 1e-12 && (a.pose.phase - td).abs() > 1e-12 {
                    assert_eq!(
                        a.stroke == Stroke::Downstroke,
                        falling,
                        "td {td} p {}",
                        a.pose.phase
                    );
                }
            }
        }
        let held = Kinematics {
            frequency_hz: 0.0,
            ..cruise(0.5)
        };
        assert!(g
            .paths(&held, 5, PathFrame::Body)
            .iter()
            .all(|s| s.stroke == Stroke::Held));
    }

    #[test]
    fn outline_is_closed_through_both_edges() {
        let (_, g) = geometry();
        let p = &g.postures(&cruise(0.5), 4, PathFrame::Body)[1];
        let o = p.outline();
        let n = p.pose.stations.len();
        assert_eq!(o.len(), 2 * n + 1);
        assert_eq!(o[0], o[2 * n]);
        assert_eq!(o[n - 1], p.pose.stations[n - 1].leading_edge);
        assert_eq!(o[n], p.pose.stations[n - 1].trailing_edge);
    }

    #[test]
    fn paths_in_still_air_advance_at_the_flight_speed() {
        let (_, g) = geometry();
        let k = cruise(0.5);
        let v = 12.1;
        let body = g.paths(&k, 16, PathFrame::Body);
        let air = g.paths(&k, 16, PathFrame::still_air(v));
        for (b, a) in body.iter().zip(&air) {
            // x0 of every point advances by V t; y0 and z0 unchanged.
            for (pb, pa) in [(b.tip, a.tip), (b.wrist, a.wrist), (b.shoulder, a.shoulder)] {
                assert!((pa[0] - pb[0] - v * b.time_s).abs() < 1e-14);
                assert_eq!((pa[1], pa[2]), (pb[1], pb[2]));
            }
        }
    }
}
