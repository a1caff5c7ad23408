//! Pure wing geometry for pictures and the wake: where the shoulder, wrist,
//! tip and the leading-edge, quarter-chord and trailing-edge points of the
//! wing are at any wingbeat phase (no physics beyond docs/model.md#kinematics-and-phases).
//!
//! Conventions are exactly the model's ([`WingModel`](super::WingModel)):
//!
//! * a point at span `r` (measured on the outstretched wing, `0 ≤ r ≤ l*`) with
//!   chordwise offset `ξ` (along the blade `x4` axis, positive towards the
//!   leading edge) has wing-axis position
//!   `p3 = (ξ, e r, 0)` on the arm (`r ≤ w`) and
//!   `p3 = (ξ, e(r − w) cos σ + e w, e(r − w) sin σ)` on the hand, with
//!   `σ = −σ_max (1 − e)` (eq 37, the sign of docs/model.md#retraction-and-hand-circumduction). `R_σ` turns about `x3`, so the
//!   hand's `x4` axis is the wing's `x3` axis and `ξ` enters `p3` unchanged.
//! * The quarter-chord line (the blade-element control points) is `ξ = 0`; the
//!   leading edge is `ξ = +¼c`, the trailing edge `ξ = −¾c`. The chord `c(r)`
//!   does not shrink with retraction (element area is `e c Δr`).
//! * Freestream (body) axes: `p0 = R_γᵀ R_φᵀ R_θᵀ p3`, shoulder at the origin,
//!   x0 forward, y0 towards the modelled (left) wing, z0 up. The right wing is
//!   the mirror image `y0 → −y0`.
//! * Phase `p = t/T` (`T = 1/f`); the joint angles are
//!   [`Kinematics::joints_at`]. A non-flapping wing (`f = 0`) is held at τ = 0.
//!
//! [`PathFrame`] optionally translates positions along the flight path: the
//! bird moves at `+V` along x0, so in axes fixed to still air the shoulder is
//! at `x = V t`.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::bird::{Bird, Planform};
use super::error::RangeError;
use super::kinematics::{Joints, Kinematics};
use super::planform::{relative_chord, Elements};
use super::rotation;
use super::variant::Resolution;

mod paths;
pub use paths::{PathPoint, PathSample, Posture, Stroke};

/// A position or vector in freestream axes `[x0, y0, z0]` (m).
pub type Point = [f64; 3];

/// Which axes positions are expressed in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum PathFrame {
    /// Body axes: freestream axes with the shoulder at the origin at every instant.
    #[default]
    Body,
    /// Freestream axes translated with the flight path: every position at time
    /// `t` gets `x0 += V (t − t_ref)`.
    ///
    /// * `reference_time_s = 0` gives axes fixed in still air that coincide
    ///   with the body axes at `t = 0`: the shoulder is at `x0 = +V t`.
    /// * `reference_time_s = t_end` gives the *trail* a point leaves in
    ///   undisturbed air as seen from the bird at `t_end`: `x0 = p(t) − V (t_end − t)`
    ///   (older positions lie further downstream, at negative `x0`).
    FlightPath {
        /// Flight speed `V` (m/s).
        speed_ms: f64,
        /// Time `t_ref` at which these axes coincide with the body axes (s).
        reference_time_s: f64,
    },
}

impl PathFrame {
    /// Axes fixed in still air, coinciding with the body axes at `t = 0`
    /// (the shoulder is at `+V t`).
    pub fn still_air(speed_ms: f64) -> PathFrame {
        PathFrame::FlightPath {
            speed_ms,
            reference_time_s: 0.0,
        }
    }

    /// The trail in undisturbed air seen from the bird at `time_s`
    /// (positions at earlier times shifted by `−V (time_s − t)`).
    pub fn trail_at(speed_ms: f64, time_s: f64) -> PathFrame {
        PathFrame::FlightPath {
            speed_ms,
            reference_time_s: time_s,
        }
    }

    /// The streamwise shift `Δx0` applied to a position at time `time_s` (m).
    pub fn shift_m(&self, time_s: f64) -> f64 {
        match *self {
            PathFrame::Body => 0.0,
            PathFrame::FlightPath {
                speed_ms,
                reference_time_s,
            } => speed_ms * (time_s - reference_time_s),
        }
    }

    fn apply(&self, p: Point, time_s: f64) -> Point {
        [p[0] + self.shift_m(time_s), p[1], p[2]]
    }
}

/// Points of the wing at one spanwise station.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Station {
    /// Span of the station on the outstretched wing `r` (m).
    pub span_m: f64,
    /// Chord `c(r)` (m).
    pub chord_m: f64,
    /// Leading edge, `+¼c` along the blade `x4` axis (m).
    pub leading_edge: Point,
    /// Quarter-chord point (on the wing's `y3` axis) (m).
    pub quarter_chord: Point,
    /// Trailing edge, `−¾c` along the blade `x4` axis (m).
    pub trailing_edge: Point,
}

/// The wing at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct WingPose {
    /// Wingbeat phase `t/T` (0 for a non-flapping wing).
    pub phase: f64,
    /// Time (s): `phase / f`, 0 for a non-flapping wing.
    pub time_s: f64,
    /// Elevation angle φ (degrees).
    pub elevation_deg: f64,
    /// Pronation angle θ (degrees).
    pub pronation_deg: f64,
    /// Extension parameter e.
    pub extension: f64,
    /// Shoulder position (the origin in body axes) (m).
    pub shoulder: Point,
    /// Wrist position (span `w` on the quarter-chord line) (m).
    pub wrist: Point,
    /// Tip position (span `l*`) (m).
    pub tip: Point,
    /// The requested spanwise stations, root to tip.
    pub stations: Vec<Station>,
}

/// Precomputed rotation of one instant: `C = R_θ R_φ R_γ` (freestream → wing
/// axes) and the hand fold.
#[derive(Debug, Clone, Copy)]
pub struct Orientation {
    /// `R_θ R_φ R_γ`.
    pub freestream_to_wing: Matrix3<f64>,
    /// Extension e.
    pub extension: f64,
    /// `cos σ`.
    pub cos_sigma: f64,
    /// `sin σ`.
    pub sin_sigma: f64,
}

/// A bird's wing laid out for geometric queries.
#[derive(Debug, Clone)]
pub struct WingGeometry {
    elements: Elements,
    wing_length_m: f64,
    wrist_m: f64,
    max_circumduction_rad: f64,
    chord_scale_m: f64,
    planform: Planform,
}

impl WingGeometry {
    /// Lay out `bird`'s wing with the model's `resolution.elements` blade
    /// elements (the chord scale is the model's: `Σ c_j Δr = S*`).
    pub fn new(bird: &Bird, resolution: Resolution) -> Result<WingGeometry, RangeError> {
        resolution.validate()?;
        bird.validate()?;
        let elements = Elements::new(bird, resolution.elements);
        let shape_area: f64 = elements
            .span_m
            .iter()
            .map(|&r| relative_chord(&bird.planform, r / bird.wing_length_m))
            .sum::<f64>()
            * elements.width_m;
        Ok(WingGeometry {
            wing_length_m: bird.wing_length_m,
            wrist_m: elements.wrist_m,
            max_circumduction_rad: bird.max_circumduction_deg.to_radians(),
            chord_scale_m: bird.wing_area_m2 / shape_area,
            planform: bird.planform.clone(),
            elements,
        })
    }

    /// The blade elements (the model's layout).
    pub fn elements(&self) -> &Elements {
        &self.elements
    }

    /// Outstretched wing length `l*` (m).
    pub fn wing_length_m(&self) -> f64 {
        self.wing_length_m
    }

    /// Wrist position on the outstretched wing `w = (1 − h) l*` (m).
    pub fn wrist_m(&self) -> f64 {
        self.wrist_m
    }

    /// Chord at span `r` (m), the model's planform and scale (`c(l*) = 0` for
    /// the default elliptic tip).
    pub fn chord_m(&self, span_m: f64) -> f64 {
        self.chord_scale_m * relative_chord(&self.planform, span_m / self.wing_length_m)
    }

    /// Mean chord `S*/l*` of the outstretched wing (m).
    pub fn mean_chord_m(&self) -> f64 {
        self.elements.chord_m.iter().sum::<f64>() * self.elements.width_m / self.wing_length_m
    }

    /// Rotation and hand fold for given joint angles.
    pub fn orientation(&self, kinematics: &Kinematics, joints: &Joints) -> Orientation {
        let r_gamma = rotation::stroke_plane(kinematics.stroke_plane_deg.to_radians());
        let r_phi = rotation::elevation(joints.elevation_rad);
        let r_theta = rotation::pronation(joints.pronation_rad);
        let sigma = -self.max_circumduction_rad * (1.0 - joints.extension);
        // Same association as the model: (R_θ R_φ) R_γ.
        let arm = r_theta * r_phi;
        Orientation {
            freestream_to_wing: arm * r_gamma,
            extension: joints.extension,
            cos_sigma: sigma.cos(),
            sin_sigma: sigma.sin(),
        }
    }

    /// Orientation at wingbeat phase `p = t/T`.
    pub fn orientation_at(&self, kinematics: &Kinematics, phase: f64) -> Orientation {
        self.orientation(kinematics, &kinematics.joints_at(phase))
    }

    /// Wing-axis position `p3` of the point at span `r` and chordwise offset
    /// `ξ` (positive towards the leading edge) (eq 37).
    pub fn wing_axes_point(&self, o: &Orientation, span_m: f64, chord_offset_m: f64) -> Point {
        let e = o.extension;
        if span_m > self.wrist_m {
            let w = self.wrist_m;
            [
                chord_offset_m,
                e * (span_m - w) * o.cos_sigma + e * w,
                e * (span_m - w) * o.sin_sigma,
            ]
        } else {
            [chord_offset_m, e * span_m, 0.0]
        }
    }

    /// Body-axis position `p0 = (R_θ R_φ R_γ)ᵀ p3` of the point at span `r`
    /// and chordwise offset `ξ`.
    pub fn point(&self, o: &Orientation, span_m: f64, chord_offset_m: f64) -> Point {
        let [x3, y3, z3] = self.wing_axes_point(o, span_m, chord_offset_m);
        let c = &o.freestream_to_wing;
        let mut p = [0.0; 3];
        for (axis, p_axis) in p.iter_mut().enumerate() {
            // Same summation order as the model (y3, z3 terms first).
            *p_axis = y3 * c[(1, axis)] + z3 * c[(2, axis)] + x3 * c[(0, axis)];
        }
        p
    }

    /// The spanwise direction of the blade at span `r` in body axes: the unit
    /// `y4` axis (`y3` on the arm, `R_σᵀ ŷ` on the hand), pointing root → tip.
    pub fn span_direction(&self, o: &Orientation, span_m: f64) -> Point {
        let y3 = if span_m > self.wrist_m {
            Vector3::new(0.0, o.cos_sigma, o.sin_sigma)
        } else {
            Vector3::new(0.0, 1.0, 0.0)
        };
        let v = o.freestream_to_wing.transpose() * y3;
        [v.x, v.y, v.z]
    }

    /// The wing at phase `p` with the given spanwise stations (m, on the
    /// outstretched wing), in `frame`.
    pub fn pose(
        &self,
        kinematics: &Kinematics,
        phase: f64,
        stations_m: &[f64],
        frame: PathFrame,
    ) -> WingPose {
        let joints = kinematics.joints_at(phase);
        let o = self.orientation(kinematics, &joints);
        let time_s = time_of_phase(kinematics, phase);
        let at = |r: f64, xi: f64| frame.apply(self.point(&o, r, xi), time_s);
        WingPose {
            phase,
            time_s,
            elevation_deg: joints.elevation_rad.to_degrees(),
            pronation_deg: joints.pronation_rad.to_degrees(),
            extension: joints.extension,
            shoulder: frame.apply([0.0; 3], time_s),
            wrist: at(self.wrist_m, 0.0),
            tip: at(self.wing_length_m, 0.0),
            stations: stations_m
                .iter()
                .map(|&r| {
                    let c = self.chord_m(r);
                    Station {
                        span_m: r,
                        chord_m: c,
                        leading_edge: at(r, 0.25 * c),
                        quarter_chord: at(r, 0.0),
                        trailing_edge: at(r, -0.75 * c),
                    }
                })
                .collect(),
        }
    }

    /// The wing at phase `p` with a station at every element control point.
    pub fn element_pose(&self, kinematics: &Kinematics, phase: f64, frame: PathFrame) -> WingPose {
        self.pose(kinematics, phase, &self.elements.span_m, frame)
    }

    /// The wing at phase `p` with stations at the element boundaries
    /// `0, Δr, …, l*` (an outline for pictures).
    pub fn outline_pose(&self, kinematics: &Kinematics, phase: f64, frame: PathFrame) -> WingPose {
        let n = self.elements.len();
        let stations: Vec<f64> = (0..=n).map(|j| j as f64 * self.elements.width_m).collect();
        self.pose(kinematics, phase, &stations, frame)
    }
}

/// Time of phase `p` in the first beat: `p / f`, or 0 for a non-flapping wing.
pub fn time_of_phase(kinematics: &Kinematics, phase: f64) -> f64 {
    if kinematics.frequency_hz > 0.0 {
        phase / kinematics.frequency_hz
    } else {
        0.0
    }
}

/// Phase `f t` modulo 1 of time `t`, or 0 for a non-flapping wing.
pub fn phase_of_time(kinematics: &Kinematics, time_s: f64) -> f64 {
    if kinematics.frequency_hz > 0.0 {
        let p = (time_s * kinematics.frequency_hz).rem_euclid(1.0);
        if p >= 1.0 {
            0.0
        } else {
            p
        }
    } else {
        0.0
    }
}

/// Mirror a point of the modelled (left) wing onto the right wing (`y0 → −y0`).
pub fn mirror(p: Point) -> Point {
    [p[0], -p[1], p[2]]
}

#[cfg(test)]
mod tests;
