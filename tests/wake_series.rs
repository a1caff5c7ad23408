//! The wake at every stored step (`wake::series`, docs/formats.md#wake-series):
//! recording it leaves the wake's numbers as they were, bit for bit; its
//! frames are the wake as it grows; its size stays within the documented
//! bound.

use wingbeat::model::Kinematics;
use wingbeat::model::*;
use wingbeat::wake::*;

mod wake_support;

use wake_support::{cruise, small};

/// The Table 4 wingbeat's wake with `s`, and its series.
fn run_series(s: &WakeSettings) -> (Wake, WakeSeries) {
    simulate_series(
        &Bird::pigeon(),
        &Kinematics::TABLE_4,
        &cruise(),
        s,
        &|_, _| {},
    )
    .unwrap()
}

/// FNV-1a over the bits of every number of the wake's markers, snapshots
/// and RMS geometry.
fn digest(w: &Wake) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: f64| {
        for b in x.to_bits().to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    let markers = w
        .markers
        .iter()
        .chain(w.snapshots.iter().flat_map(|s| s.markers.iter()));
    for m in markers {
        m.position.iter().chain(&m.strength).for_each(|&x| eat(x));
        eat(m.circulation_m2_s);
        eat(m.release_time_s);
    }
    for r in &w.rms {
        eat(r.rms_radius_m);
        eat(r.rms_distortion_m);
    }
    h
}

/// The digest of the small Table 4 wake as the march computed it before it
/// recorded a series (main at ac51647); recording must not change a bit.
const SMALL_WAKE_DIGEST: u64 = 0x6596_4db3_a436_9b11;

#[test]
fn recording_the_series_leaves_the_wake_bit_identical() {
    let w = simulate(
        &Bird::pigeon(),
        &Kinematics::TABLE_4,
        &cruise(),
        &small(),
        &|_, _| {},
    )
    .unwrap();
    assert_eq!(digest(&w), SMALL_WAKE_DIGEST, "{:#x}", digest(&w));
    let (with_series, _) = run_series(&small());
    assert_eq!(with_series, w);
}

#[test]
fn the_series_has_a_frame_every_release_period_ending_at_the_final_wake() {
    let (w, series) = run_series(&small());
    // 30 releases (every 8 steps of 1/(80 f)) and the end: 31 frames.
    let period = 1.0 / Kinematics::TABLE_4.frequency_hz;
    assert_eq!(series.every_steps, 8);
    assert!((series.interval_s - period / 10.0).abs() < 1e-15);
    assert_eq!(series.frames.len(), 31);
    for (i, f) in series.frames.iter().enumerate() {
        assert_eq!(f.step, 8 * i);
        assert_eq!(f.rows, (i + 1).min(30), "one more row per release");
        assert_eq!(f.position_m.len(), 4 * f.rows);
        assert_eq!(f.strength_m3_s.len(), 4 * f.rows);
    }
    let last = series.frames.last().unwrap();
    assert_eq!(last.time_s, w.time_s);
    assert_eq!(
        series.markers(last),
        w.markers,
        "the last frame is the wake"
    );
    // A marker keeps its release time and circulation (Kelvin) and moves
    // with the stream: each frame's oldest row is further downstream.
    let x_oldest: Vec<f64> = series.frames.iter().map(|f| f.position_m[0][0]).collect();
    assert!(x_oldest.windows(2).all(|p| p[1] < p[0]), "{x_oldest:?}");
    let mid = series.markers(&series.frames[12]);
    assert_eq!(mid.len(), 2 * 4 * 13);
    let final_left = |k: usize, j: usize| &w.markers[k * 30 + j];
    for m in mid.iter().filter(|m| m.wing == Wing::Left) {
        let f = final_left(m.filament, m.release_index);
        assert_eq!(m.circulation_m2_s, f.circulation_m2_s);
        assert_eq!(m.release_time_s, f.release_time_s);
    }
    // The right wing is the left's mirror image.
    assert_eq!(mid[4 * 13].position[1], -mid[0].position[1]);
}

#[test]
fn a_long_wake_stores_fewer_frames_within_the_bound() {
    // 40 releases per beat over 3 beats would store 8 (1 + … + 120) + 960
    // marker states at every release; the stride keeps it within the bound.
    let s = WakeSettings {
        control_points: 8,
        releases_per_beat: 40,
        steps_per_beat: 80,
        beats: 3,
        elements: 8,
        ..WakeSettings::default()
    };
    let (w, series) = run_series(&s);
    assert!(series.marker_states() <= series::MAX_MARKER_STATES);
    assert!(series.every_steps > 2 && series.every_steps % 2 == 0);
    assert_eq!(series.markers(series.frames.last().unwrap()), w.markers);
    let bytes = serde_json::to_vec(&series).unwrap().len();
    // About 130 bytes per state (docs/formats.md#wake-series).
    assert!(bytes < 150 * series.marker_states() + 100_000, "{bytes}");
}

/// A glide has no wingbeat phase: its field planes were stored once per
/// requested snapshot phase, identical grids; now once per plane.
#[test]
fn glide_wakes_store_one_grid_per_plane_not_one_per_phase() {
    let g = glide_case(&Bird::pigeon(), 0.6, None).unwrap();
    let s = WakeSettings {
        control_points: 4,
        elements: 8,
        glide: GlideTiming {
            duration_s: Some(0.05),
            ..GlideTiming::default()
        },
        ..WakeSettings::default()
    };
    let w = simulate(&Bird::pigeon(), &g.kinematics, &g.condition, &s, &|_, _| {}).unwrap();
    assert!(w.snapshots.is_empty());
    let planes = w
        .field_planes(
            &[0.25, 0.75],
            &[-0.2, -0.4],
            &FieldPlane::centred(0.0, 0.3, 5),
        )
        .unwrap();
    assert_eq!(planes.len(), 2, "one grid per plane");
    assert_eq!(planes[0].plane.x_m, -0.2);
    assert_eq!(planes[1].plane.x_m, -0.4);
    assert!(planes
        .iter()
        .all(|p| p.phase == 0.0 && p.time_s == w.time_s));
}
