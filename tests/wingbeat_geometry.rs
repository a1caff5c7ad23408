//! Geometry of the wingbeat pictures against closed forms of docs/model.md#rotations
//! (eqs 11–13, 37, 69–71): the hover tip sphere, the extended wrist arc,
//! the retracted tip radius, and invariants over random kinematics.

use proptest::prelude::*;
use wingbeat::model::geometry::{PathFrame, Point, Stroke, WingGeometry};
use wingbeat::model::{Bird, Kinematics, Resolution};

fn pigeon() -> (Bird, WingGeometry) {
    let bird = Bird::pigeon();
    let g = WingGeometry::new(&bird, Resolution::default()).unwrap();
    (bird, g)
}

fn dist(a: Point, b: Point) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Tip distance from the shoulder for extension e (eq 37): the arm reaches
/// `e w` along y3, the hand `e (l* − w)` at the fold angle σ = −σ_max (1 − e),
/// so `|tip|² = e² (w² + (l* − w)² + 2 w (l* − w) cos σ)`.
fn tip_radius(bird: &Bird, e: f64) -> f64 {
    let (l, w) = (bird.wing_length_m, bird.wrist_m());
    let sigma = -bird.max_circumduction_deg.to_radians() * (1.0 - e);
    e * (w * w + (l - w).powi(2) + 2.0 * w * (l - w) * sigma.cos()).sqrt()
}

#[test]
fn hover_tip_path_with_e_1_lies_on_a_level_sphere_of_radius_l() {
    let (bird, g) = pigeon();
    let k = Kinematics {
        frequency_hz: 12.0,
        elevation_deg: 60.0,
        pronation_deg: 30.0,
        stroke_plane_deg: -90.0,
        extension: 1.0,
        downstroke_ratio: 0.5,
    };
    let l = bird.wing_length_m;
    for s in g.paths(&k, 256, PathFrame::Body) {
        // Rotations are orthogonal: 1e-15 m is a few ulps of 0.32 m.
        assert!(
            (dist(s.tip, s.shoulder) - l).abs() < 1e-14,
            "phase {}",
            s.phase
        );
        // Horizontal stroke plane, quarter chord on y3: the tip stays level.
        assert!(s.tip[2].abs() < 1e-14, "tip z {}", s.tip[2]);
    }
}

#[test]
fn extended_wrist_path_is_an_arc_of_radius_w() {
    let (bird, g) = pigeon();
    let k = Kinematics {
        frequency_hz: 9.15,
        elevation_deg: 55.0,
        pronation_deg: 17.2,
        stroke_plane_deg: -15.5,
        extension: 1.0,
        downstroke_ratio: 0.5,
    };
    let w = bird.wrist_m();
    let paths = g.paths(&k, 400, PathFrame::Body);
    for s in &paths {
        assert!((dist(s.wrist, s.shoulder) - w).abs() < 1e-14);
    }
    // The arc spans the chord between the extremes φ = ±Φ: 2 w sin Φ.
    let (top, bottom) = (paths[0].wrist, paths[200].wrist);
    let want = 2.0 * w * 55f64.to_radians().sin();
    assert!((dist(top, bottom) - want).abs() < 1e-14);
}

#[test]
fn retracted_upstroke_brings_the_tip_inside_l() {
    let (bird, g) = pigeon();
    let k = Kinematics::TABLE_4;
    let l = bird.wing_length_m;
    let paths = g.paths(&k, 400, PathFrame::Body);
    for s in &paths {
        let e = k.joints_at(s.phase).extension;
        let r = dist(s.tip, s.shoulder);
        assert!(
            (r - tip_radius(&bird, e)).abs() < 1e-14,
            "phase {}",
            s.phase
        );
        if s.stroke == Stroke::Upstroke && s.phase > 0.5 {
            assert!(r < l - 1e-3, "upstroke tip at {r} m, l* = {l} m");
        }
    }
    // Mid-downstroke fully extended; mid-upstroke e = E with the hand folded
    // by σ_max (1 − E) = 56.7°: 0.108 m of 0.32 m.
    assert!((dist(paths[100].tip, [0.0; 3]) - l).abs() < 1e-14);
    let mid_up = dist(paths[300].tip, [0.0; 3]);
    assert!((mid_up - tip_radius(&bird, 0.37)).abs() < 1e-14);
    assert!(mid_up < 0.35 * l);
}

fn kinematics() -> impl Strategy<Value = Kinematics> {
    (
        0.5..30.0f64,
        0.0..90.0f64,
        -90.0..90.0f64,
        -180.0..90.0f64,
        0.0..=1.0f64,
        0.1..0.9f64,
    )
        .prop_map(|(f, phi, theta, gamma, e, td)| Kinematics {
            frequency_hz: f,
            elevation_deg: phi,
            pronation_deg: theta,
            stroke_plane_deg: gamma,
            extension: e,
            downstroke_ratio: td,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Eq 37 with orthogonal rotations: |wrist − shoulder| = e w and
    /// |tip − wrist| = e (l* − w) at every instant; the edges of every
    /// station are one chord apart.
    #[test]
    fn arm_and_hand_lengths_scale_with_extension(k in kinematics(), n in 1usize..24) {
        let (bird, g) = pigeon();
        let (l, w) = (bird.wing_length_m, bird.wrist_m());
        for p in g.postures(&k, n, PathFrame::Body) {
            let e = p.pose.extension;
            prop_assert!((e - k.joints_at(p.pose.phase).extension).abs() < 1e-15);
            prop_assert!((dist(p.pose.wrist, p.pose.shoulder) - e * w).abs() < 1e-14);
            prop_assert!((dist(p.pose.tip, p.pose.wrist) - e * (l - w)).abs() < 1e-14);
            for st in &p.pose.stations {
                prop_assert!((dist(st.leading_edge, st.trailing_edge) - st.chord_m).abs() < 1e-14);
            }
            prop_assert_eq!(p.stroke, if p.pose.phase < k.downstroke_ratio {
                Stroke::Downstroke
            } else {
                Stroke::Upstroke
            });
        }
    }

    /// Still-air axes translate every point by V t along x0 and nothing else.
    #[test]
    fn still_air_axes_advance_at_the_flight_speed(k in kinematics(), v in 0.0..30.0f64) {
        let (_, g) = pigeon();
        let body = g.paths(&k, 17, PathFrame::Body);
        let air = g.paths(&k, 17, PathFrame::still_air(v));
        for (b, a) in body.iter().zip(&air) {
            let shift = v * b.phase / k.frequency_hz;
            for (pb, pa) in [(b.tip, a.tip), (b.wrist, a.wrist), (b.shoulder, a.shoulder)] {
                prop_assert!((pa[0] - pb[0] - shift).abs() < 1e-12);
                prop_assert_eq!((pa[1], pa[2]), (pb[1], pb[2]));
            }
        }
    }
}
