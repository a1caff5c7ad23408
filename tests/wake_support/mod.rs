//! What the wake tests share: the small wake they run.
#![allow(dead_code)]

use wingbeat::model::FlightCondition;
use wingbeat::wake::WakeSettings;

/// The cruise of the thesis's Table 4 wingbeat (12.1 m/s, level).
pub fn cruise() -> FlightCondition {
    FlightCondition::level(12.1)
}

/// A small flapping wake: 4 control points, 10 releases per beat, 80 steps.
pub fn small() -> WakeSettings {
    WakeSettings {
        control_points: 4,
        releases_per_beat: 10,
        steps_per_beat: 80,
        beats: 3,
        elements: 16,
        ..WakeSettings::default()
    }
}
