//! Physics and contract tests of the free wake (thesis §4.4, §5.6; docs/model.md#wake).
//! Run with `cargo test --release`; small settings except one default run.

mod wake_support;

use wingbeat::export::wake::{fields_csv, fields_vtk, markers_csv, wake_json, wake_vtk};
use wingbeat::model::geometry::{PathFrame, WingGeometry};
use wingbeat::model::*;
use wingbeat::wake::diagnostics::{beat_budget, circulation_budget};
use wingbeat::wake::*;

fn pigeon() -> Bird {
    Bird::pigeon()
}

use wake_support::{cruise, small};

fn run(kin: &Kinematics, cond: &FlightCondition, s: &WakeSettings) -> Wake {
    simulate(&pigeon(), kin, cond, s, &|_, _| {}).expect("stable wake")
}

fn left(w: &Wake) -> impl Iterator<Item = &Marker> {
    w.markers.iter().filter(|m| m.wing == Wing::Left)
}

#[test]
fn default_settings_give_960_markers_and_a_converged_rms_geometry() {
    // docs/model.md#wake defaults for the Table 4 pigeon: 2 × 8 × 20 × 3 markers, and
    // the thesis's convergence criterion (< 1 % change after three beats).
    let w = run(&Kinematics::TABLE_4, &cruise(), &WakeSettings::default());
    assert_eq!(w.markers.len(), 960);
    assert_eq!(w.settings.steps, 1200);
    assert!(w.model.converged);
    let mean_chord = 0.0316 / 0.32;
    assert!((w.settings.core.radius_m - 0.25 * mean_chord).abs() < 1e-12);
    assert_eq!(w.rms.len(), 3);
    let last = w.rms[2];
    assert_eq!(last.markers, 320);
    assert!(last.relative_change.unwrap() < 0.01, "{last:?}");
    // The wake trails the bird and the mutual induction has deformed it.
    assert!(w.markers.iter().all(|m| m.position[0] < 0.05));
    assert!(last.rms_distortion_m > 0.01);
    // Markers are at most one beat's flight plus a wing length behind.
    let reach = 3.0 * 12.1 / 9.15 + 0.32;
    assert!(w.markers.iter().all(|m| m.position[0] > -reach * 1.1));
    // Snapshots at mid-downstroke and mid-upstroke of the last beat.
    assert_eq!(w.snapshots.len(), 2);
    assert!((w.snapshots[0].time_s - 2.25 / 9.15).abs() < 1e-9);
}

#[test]
fn markers_leave_the_control_points_and_convect_with_the_stream_without_lift() {
    // Inertia-only: no aerodynamic loads, zero circulation, no induction; the
    // markers then sit exactly where the stream carried them from the wing.
    let kin = Kinematics::TABLE_4;
    let s = WakeSettings {
        variant: Some(Variant::InertiaOnly),
        ..small()
    };
    let w = run(&kin, &cruise(), &s);
    assert!(w.markers.iter().all(|m| m.circulation_m2_s == 0.0));
    let g = WingGeometry::new(
        &pigeon(),
        Resolution {
            elements: 16,
            timesteps: 80,
        },
    )
    .unwrap();
    for m in left(&w) {
        let r = w.settings.control_point_span_m[m.filament];
        let p = g.path_at_times(
            &kin,
            r,
            0.0,
            &[m.release_time_s],
            PathFrame::trail_at(12.1, w.time_s),
        )[0]
        .position;
        for axis in 0..3 {
            assert!((m.position[axis] - p[axis]).abs() < 1e-9, "{m:?} vs {p:?}");
        }
    }
    assert!(w.rms.iter().all(|r| r.rms_distortion_m < 1e-9));
}

#[test]
fn right_wing_is_the_mirror_of_the_left() {
    let w = run(&Kinematics::TABLE_4, &cruise(), &small());
    let n = w.markers.len() / 2;
    for (l, r) in w.markers[..n].iter().zip(&w.markers[n..]) {
        assert_eq!(l.wing, Wing::Left);
        assert_eq!(r.wing, Wing::Right);
        assert_eq!(r.position, [l.position[0], -l.position[1], l.position[2]]);
        assert_eq!(r.strength, [-l.strength[0], l.strength[1], -l.strength[2]]);
        assert_eq!(r.circulation_m2_s, -l.circulation_m2_s);
    }
}

#[test]
fn shed_circulation_of_a_periodic_beat_sums_to_zero() {
    let s = WakeSettings {
        shed_vorticity: ShedVorticity::Lattice,
        ..small()
    };
    let w = run(&Kinematics::TABLE_4, &cruise(), &s);
    assert!(!w.shed.is_empty());
    for wing in [Wing::Left, Wing::Right] {
        for beat in 0..3 {
            let b = beat_budget(&w, wing, beat);
            assert_eq!(b.markers, 4 * 10);
            // Trailing: Γ_{k−1} − Γ_k telescopes to zero at every release.
            assert!(b.trailing_sum_m2_s.abs() < 1e-12 * b.trailing_abs_m2_s.max(1.0));
            assert!(b.trailing_abs_m2_s > 0.1);
            if beat > 0 {
                // Shed: Σ over a beat of Γ(t_j) − Γ(t_{j−1}) = 0 (periodic).
                assert!(
                    b.shed_sum_m2_s.abs() < 1e-12 * b.shed_abs_m2_s,
                    "beat {beat}: {b:?}"
                );
                assert!(b.shed_abs_m2_s > 0.1);
            } else {
                // The first beat includes the starting vortex Γ_i(0).
                assert!(b.shed_sum_m2_s.abs() > 0.0);
            }
        }
        // Over the whole run: what is left is the bound circulation at the last release.
        let all = circulation_budget(&w.markers, &w.shed, wing, -1.0, 1e9);
        assert!(all.trailing_sum_m2_s.abs() < 1e-12 * all.trailing_abs_m2_s);
    }
}

#[test]
fn release_while_extended_releases_only_at_mid_downstroke() {
    let s = WakeSettings {
        release_only_extended: true,
        shed_vorticity: ShedVorticity::Lattice,
        releases_per_beat: 20,
        ..small()
    };
    let kin = Kinematics::TABLE_4;
    let w = run(&kin, &cruise(), &s);
    // e > 0.999 only within ~±2° of mid-downstroke for E = 0.37: one release
    // (phase 0.25) per beat, each its own segment.
    assert_eq!(w.markers.len(), 2 * 4 * 3);
    for m in &w.markers {
        let phase = (m.release_time_s * kin.frequency_hz).rem_euclid(1.0);
        assert!((phase - 0.25).abs() < 1e-9, "{phase}");
        assert_eq!(m.segment, m.release_index);
    }
    // Start and stop vortices of each closed segment cancel.
    for beat in 0..2 {
        let b = beat_budget(&w, Wing::Left, beat);
        assert!(b.shed_sum_m2_s.abs() < 1e-12 * b.shed_abs_m2_s, "{b:?}");
    }
}

#[test]
fn glide_case_reaches_the_stated_lift_coefficient() {
    for cl in [0.6, 1.6] {
        let g = glide_case(&pigeon(), cl, None).unwrap();
        let model = WingModel::new(&pigeon(), Resolution::default()).unwrap();
        let e = model
            .evaluate(
                &g.kinematics,
                &g.condition,
                &EvalOptions {
                    variant: Variant::NoInduced,
                    histories: true,
                    ..EvalOptions::default()
                },
            )
            .unwrap();
        let h = e.histories.unwrap();
        for &c in &h.lift_coefficient {
            assert!((c - cl).abs() < 1e-12, "{c} vs {cl}");
        }
        // Lift of both wings (perpendicular to the level stream) carries the
        // weight at the chosen speed.
        assert!((e.fz_n - 0.40 * 9.81).abs() < 1e-9, "{}", e.fz_n);
        let lift = 0.5 * 1.225 * g.condition.speed_ms.powi(2) * 2.0 * 0.0316 * cl;
        assert!((lift - 0.40 * 9.81).abs() < 1e-9);
    }
    assert!(glide_case(&pigeon(), 1.7, None).is_err());
}

fn glide(cl: f64, s: &WakeSettings) -> (GlideCase, Wake) {
    let g = glide_case(&pigeon(), cl, None).unwrap();
    let w = simulate(&pigeon(), &g.kinematics, &g.condition, s, &|_, _| {}).unwrap();
    (g, w)
}

/// Strongest positive and negative ω_x (value, y) on the plane among nodes with
/// `|y|` in `[lo, hi]`.
fn extremes(f: &FieldGrid, lo: f64, hi: f64) -> ((f64, f64), (f64, f64)) {
    let (mut max, mut min) = ((0.0, 0.0), (0.0, 0.0));
    for iz in 0..f.plane.nz {
        for iy in 0..f.plane.ny {
            let y = f.y_m[iy];
            if y.abs() < lo || y.abs() > hi {
                continue;
            }
            let o = f.vorticity_at(iy, iz);
            if o > max.0 {
                max = (o, y);
            }
            if o < min.0 {
                min = (o, y);
            }
        }
    }
    (max, min)
}

#[test]
fn glide_has_opposite_tip_vortices_and_downwash_between_them() {
    let (_, w) = glide(0.6, &WakeSettings::default());
    assert_eq!(w.settings.variant, Variant::NoInduced);
    assert!(w.rms.is_empty());
    // Filament circulation: tip positive on the left, root negative; mirrored.
    let tip = 7;
    for m in &w.markers {
        let sign = if m.wing == Wing::Left { 1.0 } else { -1.0 };
        if m.filament == tip {
            assert!(sign * m.circulation_m2_s > 0.0);
        }
        if m.filament == 0 {
            assert!(sign * m.circulation_m2_s < 0.0);
        }
    }
    let plane = FieldPlane {
        x_m: -0.5,
        y_range_m: [-0.45, 0.45],
        z_range_m: [-0.25, 0.15],
        ny: 91,
        nz: 41,
    };
    let f = w.field_at_end(&plane).unwrap();
    // Tip vortices (|y| > 0.2): ω_x > 0 behind the left tip (y > 0), < 0
    // behind the right one, mirror symmetric; rolled up slightly inboard.
    let (max, min) = extremes(&f, 0.2, 1.0);
    assert!(
        max.0 > 20.0 && (0.25..0.33).contains(&max.1),
        "left tip {max:?}"
    );
    assert!(
        min.0 < -20.0 && (-0.33..-0.25).contains(&min.1),
        "right tip {min:?}"
    );
    assert!((max.0 + min.0).abs() < 1e-9 * max.0 && max.1 == -min.1);
    // Root vortices (free root ends, thesis §4.4.1): the opposite senses.
    let (rmax, rmin) = extremes(&f, 0.0, 0.1);
    assert!(rmin.1 > 0.0 && rmax.1 < 0.0, "{rmax:?} {rmin:?}");
    // Downwash between each root and tip vortex, upwash outboard of the tips.
    let iz0 = plane.nz - 1 - 15; // z = 0
    assert!(f.z_m[iz0].abs() < 1e-12);
    for iy in 0..plane.ny {
        let (y, vz) = (f.y_m[iy], f.velocity_at(iy, iz0)[2]);
        if (0.06..=0.27).contains(&y.abs()) {
            assert!(vz < -0.3, "downwash at y = {y}: {vz}");
        }
        if y.abs() >= 0.36 {
            assert!(vz > 0.0, "upwash at y = {y}: {vz}");
        }
    }
    // The counter-rotating root pair induces upwash on the centre line
    // (the thesis reports downwash there; see the module docs of `shedding`).
    let mid = plane.ny / 2;
    assert!(f.velocity_at(mid, iz0)[2] > 0.0);
    assert!(f.velocity_at(mid, iz0)[1].abs() < 1e-12);
    // More lift, more circulation: c_l = 1.6 gives stronger tip vortices.
    let (_, w16) = glide(1.6, &WakeSettings::default());
    let f16 = w16.field_at_end(&plane).unwrap();
    assert!(extremes(&f16, 0.2, 1.0).0 .0 > max.0);
}

#[test]
fn glide_with_root_filaments_at_the_shoulder_has_downwash_everywhere_between_the_tips() {
    // Root control point on the plane of symmetry: the two root filaments
    // coincide and cancel, the classical lifting-line wake.
    let fractions: Vec<f64> = (0..8).map(|k| k as f64 / 7.0).collect();
    let s = WakeSettings {
        span_fractions: Some(fractions),
        ..WakeSettings::default()
    };
    let (_, w) = glide(0.6, &s);
    let plane = FieldPlane {
        x_m: -0.5,
        y_range_m: [-0.45, 0.45],
        z_range_m: [-0.25, 0.15],
        ny: 91,
        nz: 41,
    };
    let f = w.field_at_end(&plane).unwrap();
    let iz0 = plane.nz - 1 - 15;
    for iy in 0..plane.ny {
        let (y, vz) = (f.y_m[iy], f.velocity_at(iy, iz0)[2]);
        if y.abs() <= 0.27 {
            assert!(vz < -0.3, "downwash at y = {y}: {vz}");
        }
    }
    let (max, min) = extremes(&f, 0.0, 1.0);
    assert!(
        max.1 > 0.25 && min.1 < -0.25,
        "tip vortices dominate: {max:?} {min:?}"
    );
}

#[test]
fn field_vorticity_over_a_plane_equals_the_circulation_crossing_it() {
    // A three-filament glide: root −Γ0, middle Γ0 − Γ1, tip Γ1. Outboard of a
    // cut between the root and middle filaments the vorticity crossing the
    // plane is Γ0, the inner strip's bound circulation; over the whole half
    // plane it is zero.
    let s = WakeSettings {
        control_points: 3,
        glide: GlideTiming {
            duration_s: Some(3.0 / 13.0),
            ..GlideTiming::default()
        },
        ..WakeSettings::default()
    };
    let (g, w) = glide(0.6, &s);
    let gamma0 = -left(&w).find(|m| m.filament == 0).unwrap().circulation_m2_s;
    let tip = left(&w).find(|m| m.filament == 2).unwrap().circulation_m2_s;
    assert!(gamma0 > 0.3 && tip > 0.0);
    // Γ0 = ½ V c0 c_l on the constant-chord inner strip (one element at its
    // outer edge straddles the start of the taper: 1e-6).
    let c0 = WingGeometry::new(&pigeon(), Resolution::default())
        .unwrap()
        .chord_m(0.0);
    let want = 0.5 * g.condition.speed_ms * c0 * 0.6;
    assert!((gamma0 - want).abs() < 1e-5 * want, "{gamma0} vs {want}");
    let cut = 0.5 * (w.settings.control_point_span_m[0] + w.settings.control_point_span_m[1]);
    let plane = FieldPlane {
        x_m: -1.5,
        y_range_m: [0.0, 0.55],
        z_range_m: [-0.3, 0.2],
        ny: 111,
        nz: 101,
    };
    let f = w.field_at_end(&plane).unwrap();
    let outboard = f.vorticity_integral([cut, 1.0]);
    assert!(
        (outboard - gamma0).abs() < 0.03 * gamma0,
        "∫ω dA = {outboard} vs Γ0 = {gamma0}"
    );
    let half = f.vorticity_integral([0.0, 1.0]);
    assert!(half.abs() < 0.05 * gamma0, "half plane {half}");
}

#[test]
fn simulation_is_bit_identical_for_any_thread_count() {
    let kin = Kinematics::TABLE_4;
    let s = WakeSettings {
        shed_vorticity: ShedVorticity::Lattice,
        ..small()
    };
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let two = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let a = one.install(|| run(&kin, &cruise(), &s));
    let b = two.install(|| run(&kin, &cruise(), &s));
    assert_eq!(a, b);
    let plane = FieldPlane::centred(-0.3, 0.4, 17);
    let fa = one.install(|| a.field_at_phase(0.25, &plane).unwrap().unwrap());
    let fb = two.install(|| b.field_at_phase(0.25, &plane).unwrap().unwrap());
    assert_eq!(fa, fb);
}

#[test]
fn blow_up_is_an_error_with_the_step_and_the_marker() {
    let s = WakeSettings {
        blow_up_factor: 1e-3,
        ..small()
    };
    match simulate(&pigeon(), &Kinematics::TABLE_4, &cruise(), &s, &|_, _| {}) {
        Err(WakeError::BlowUp {
            step,
            marker,
            reason: BlowUpReason::TooFast { speed_ms, limit_ms },
            ..
        }) => {
            assert!((1..10).contains(&step), "step {step}");
            assert!(marker < 4);
            assert!(speed_ms > limit_ms);
        }
        other => panic!("expected a blow-up, got {other:?}"),
    }
    // The thesis's lumped point kernel over-induces between the two wings'
    // root filaments of a retracting wing (§5.6.2); it is reported, not returned.
    let s = WakeSettings {
        kernel: VortexKernel::Point,
        ..WakeSettings::default()
    };
    let r = simulate(&pigeon(), &Kinematics::TABLE_4, &cruise(), &s, &|_, _| {});
    assert!(
        matches!(r, Err(WakeError::BlowUp { .. })),
        "{:?}",
        r.map(|w| w.markers.len())
    );
    let msg = r.unwrap_err().to_string();
    assert!(msg.contains("step") && msg.contains("marker"), "{msg}");
}

#[test]
fn bad_settings_are_refused_by_name() {
    let cases = [
        WakeSettings {
            control_points: 1,
            ..small()
        },
        WakeSettings {
            releases_per_beat: 7,
            ..small()
        },
        WakeSettings {
            core_radius_m: Some(0.001),
            ..small()
        },
        WakeSettings {
            snapshot_phases: vec![1.0],
            ..small()
        },
        WakeSettings {
            span_fractions: Some(vec![0.1, 0.5, 0.4, 1.0]),
            ..small()
        },
    ];
    let names = [
        "control_points",
        "releases_per_beat",
        "core_radius_m",
        "snapshot_phases",
        "span_fractions",
    ];
    for (s, name) in cases.iter().zip(names) {
        let e = simulate(&pigeon(), &Kinematics::TABLE_4, &cruise(), s, &|_, _| {}).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
    let g = glide_case(&pigeon(), 0.6, None).unwrap();
    let e = simulate(
        &pigeon(),
        &g.kinematics,
        &FlightCondition::level(0.0),
        &small(),
        &|_, _| {},
    )
    .unwrap_err();
    assert!(e.to_string().contains("speed_ms"), "{e}");
}

#[test]
fn progress_is_reported_every_step() {
    let count = std::cell::Cell::new(0usize);
    let last = std::cell::Cell::new((0usize, 0usize));
    let s = small();
    simulate(
        &pigeon(),
        &Kinematics::TABLE_4,
        &cruise(),
        &s,
        &|n, total| {
            count.set(count.get() + 1);
            last.set((n, total));
        },
    )
    .unwrap();
    assert_eq!(count.get(), 240);
    assert_eq!(last.get(), (240, 240));
}

#[test]
fn hover_wake_moves_down_under_its_own_induction() {
    // V = 0: circulation from the local speed; no stream carries the wake,
    // the induced downwash does.
    let kin = Kinematics {
        frequency_hz: 8.0,
        elevation_deg: 75.0,
        pronation_deg: 60.0,
        stroke_plane_deg: -90.0,
        extension: 1.0,
        downstroke_ratio: 0.5,
    };
    let s = WakeSettings {
        beats: 2,
        ..small()
    };
    let w = run(&kin, &FlightCondition::level(0.0), &s);
    let first_row: Vec<&Marker> = left(&w).filter(|m| m.release_index < 10).collect();
    let mean_z = first_row.iter().map(|m| m.position[2]).sum::<f64>() / first_row.len() as f64;
    assert!(mean_z < -0.02, "first beat's markers sink: {mean_z}");
}

#[test]
fn exports_are_consistent() {
    let s = WakeSettings {
        shed_vorticity: ShedVorticity::Lattice,
        ..small()
    };
    let w = run(&Kinematics::TABLE_4, &cruise(), &s);
    let csv = markers_csv(&w.markers);
    assert_eq!(csv.lines().count(), w.markers.len() + 1);
    let json = wake_json(&w).unwrap();
    let back: Wake = serde_json::from_str(&json).unwrap();
    assert_eq!(back.markers, w.markers);
    let vtk = wake_vtk(&w.markers, "pigeon wake");
    assert!(vtk.contains(&format!("POINTS {} double", w.markers.len())));
    // 2 wings × 4 filaments polylines; 2 × 3 strips × 29 row gaps of quads.
    assert!(vtk.contains("LINES 8 "), "{}", &vtk[..200]);
    assert!(vtk.contains(&format!("POLYGONS {} ", 2 * 3 * 29)));
    let f = w
        .field_at_phase(0.75, &FieldPlane::centred(-0.2, 0.4, 9))
        .unwrap()
        .unwrap();
    let grids = [f.clone(), f];
    assert_eq!(fields_csv(&grids).lines().count(), 1 + 2 * 81);
    let legacy = fields_vtk(&grids, "f");
    assert!(legacy.contains("POINTS 162 double"));
    assert!(legacy.contains("CELLS 128 640"), "2 × 8 × 8 quads");
}
