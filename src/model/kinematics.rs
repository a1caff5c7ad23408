//! Wingbeat parameterisation (thesis eqs 69–71, §4.3.2) and the flight condition.
//!
//! With τ = ω t′ (docs/model.md#kinematics-and-phases, the phase fixed so the wing is highest at t = 0,
//! pronated most and fully extended at mid-downstroke):
//!
//! ```text
//! φ = Φ cos τ        θ = Θ sin τ        e = ½(1 − E) sin τ + ½(1 + E)
//! ```
//!
//! `t′` is the phase-transformed time for downstroke ratio `T_d` (Wu & Popović):
//! with `p = t/T`, `p′ = p/(2T_d)` for `p < T_d`, else
//! `p′ = ½ + (p − T_d)/(2(1 − T_d))`; `T_d = ½` is the identity.

use serde::{Deserialize, Serialize};

use super::error::{check_range, RangeError};
use super::variables::Variable;

/// Accelerations along the flight path the model accepts (m/s², ≈ ±10 g).
pub const ACCELERATION_RANGE_MS2: (f64, f64) = (-100.0, 100.0);

/// Descent angles the model accepts (degrees; −90 climbs vertically).
pub const DESCENT_RANGE_DEG: (f64, f64) = (-90.0, 90.0);

/// The wing kinematic variables of one wingbeat (thesis Table 2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Kinematics {
    /// Wingbeat frequency `f` (Hz); 0 is a non-flapping wing held at τ = 0.
    pub frequency_hz: f64,
    /// Elevation amplitude `Φ` (degrees).
    pub elevation_deg: f64,
    /// Pronation amplitude `Θ` (degrees).
    pub pronation_deg: f64,
    /// Stroke-plane angle `γ` (degrees); −90° is a horizontal stroke plane.
    pub stroke_plane_deg: f64,
    /// Extension amplitude `E`: wing length at mid-upstroke over the full length.
    pub extension: f64,
    /// Downstroke ratio `T_d`: downstroke duration over the wingbeat period.
    pub downstroke_ratio: f64,
}

/// The rectilinear flight condition of the bird (eqs 5–6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct FlightCondition {
    /// Flight speed `V∞` (m/s) along x0.
    pub speed_ms: f64,
    /// Acceleration along the flight path `a` (m/s²).
    pub acceleration_ms2: f64,
    /// Descent angle `β` (degrees); positive descends, negative climbs.
    pub descent_deg: f64,
}

impl FlightCondition {
    /// Steady level flight at `speed_ms`.
    pub fn level(speed_ms: f64) -> FlightCondition {
        FlightCondition {
            speed_ms,
            acceleration_ms2: 0.0,
            descent_deg: 0.0,
        }
    }

    /// Check the condition against the ranges the model is defined on.
    pub fn validate(&self) -> Result<(), RangeError> {
        let speed = Variable::SpeedMs;
        let (lo, hi) = speed.model_range();
        check_range(speed.key(), self.speed_ms, lo, hi)?;
        let (lo, hi) = ACCELERATION_RANGE_MS2;
        check_range("acceleration_ms2", self.acceleration_ms2, lo, hi)?;
        let (lo, hi) = DESCENT_RANGE_DEG;
        check_range("descent_deg", self.descent_deg, lo, hi)
    }
}

impl Kinematics {
    /// The thesis's Table 4 minimum-power cruise wingbeat of the pigeon
    /// (§5.1; at 12.1 m/s, the `wingbeat bench eval` workload).
    pub const TABLE_4: Kinematics = Kinematics {
        frequency_hz: 9.15,
        elevation_deg: 55.0,
        pronation_deg: 17.2,
        stroke_plane_deg: -15.5,
        extension: 0.37,
        downstroke_ratio: 0.5,
    };

    /// Check the kinematics against the ranges the model is defined on
    /// ([`Variable::model_range`], wider than the default bounds of thesis Table 2).
    pub fn validate(&self) -> Result<(), RangeError> {
        for v in Variable::WING {
            let (lo, hi) = v.model_range();
            let value = v.wing_value(self).expect("a wing variable");
            check_range(v.key(), value, lo, hi)?;
        }
        Ok(())
    }

    /// Joint angles and extension at wingbeat phase `p = t/T` (0 ≤ p < 1).
    pub fn joints_at(&self, p: f64) -> Joints {
        let tau = if self.frequency_hz > 0.0 {
            std::f64::consts::TAU * transformed_phase(p, self.downstroke_ratio)
        } else {
            0.0
        };
        let (s, c) = tau.sin_cos();
        Joints {
            elevation_rad: self.elevation_deg.to_radians() * c, // eq 69
            pronation_rad: self.pronation_deg.to_radians() * s, // eq 70
            extension: 0.5 * (1.0 - self.extension) * s + 0.5 * (1.0 + self.extension), // eq 71
        }
    }
}

/// Instantaneous shoulder angles and extension parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joints {
    /// Elevation angle φ (rad).
    pub elevation_rad: f64,
    /// Pronation angle θ (rad).
    pub pronation_rad: f64,
    /// Extension parameter e (1 = fully extended).
    pub extension: f64,
}

/// Downstroke-ratio phase transform `p → p′` (Wu & Popović; thesis Fig 23b).
pub fn transformed_phase(p: f64, downstroke_ratio: f64) -> f64 {
    let td = downstroke_ratio;
    if p < td {
        p / (2.0 * td)
    } else {
        0.5 + (p - td) / (2.0 * (1.0 - td))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kin(td: f64) -> Kinematics {
        Kinematics {
            frequency_hz: 10.0,
            elevation_deg: 50.0,
            pronation_deg: 20.0,
            stroke_plane_deg: -20.0,
            extension: 0.4,
            downstroke_ratio: td,
        }
    }

    #[test]
    fn half_downstroke_ratio_is_the_identity() {
        for i in 0..100 {
            let p = i as f64 / 100.0;
            assert!((transformed_phase(p, 0.5) - p).abs() < 1e-15);
        }
    }

    #[test]
    fn downstroke_ends_at_td() {
        for td in [0.3, 0.5, 0.7] {
            assert!((transformed_phase(td, td) - 0.5).abs() < 1e-15);
        }
    }

    #[test]
    fn phase_conventions_of_design_2() {
        let k = kin(0.5);
        let top = k.joints_at(0.0);
        assert!(
            (top.elevation_rad - 50f64.to_radians()).abs() < 1e-12,
            "highest at t = 0"
        );
        let mid_down = k.joints_at(0.25);
        assert!((mid_down.pronation_rad - 20f64.to_radians()).abs() < 1e-12);
        assert!(
            (mid_down.extension - 1.0).abs() < 1e-12,
            "extended at mid-downstroke"
        );
        let mid_up = k.joints_at(0.75);
        assert!(
            (mid_up.extension - 0.4).abs() < 1e-12,
            "e = E at mid-upstroke"
        );
    }

    #[test]
    fn non_flapping_wing_is_held_at_tau_zero() {
        let k = Kinematics {
            frequency_hz: 0.0,
            ..kin(0.5)
        };
        let j = k.joints_at(0.37);
        assert!((j.elevation_rad - 50f64.to_radians()).abs() < 1e-12);
        assert_eq!(j.pronation_rad, 0.0);
        assert!((j.extension - 0.7).abs() < 1e-12);
    }
}
