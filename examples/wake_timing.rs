//! Wall time of the free wake (a benchmark, not a test):
//!
//! ```sh
//! cargo run --release --example wake_timing            # default Table 4 wake, 3 runs
//! cargo run --release --example wake_timing -- 5       # … 5 runs
//! cargo run --release --example wake_timing -- scaling # cost against beats and K
//! cargo run --release --example wake_timing -- kernel  # ns per Biot–Savart pair
//! ```
//!
//! The default run is the default of docs/model.md#wake: the thesis's Table 4 pigeon kinematics
//! (f = 9.15 Hz, Φ = 55°, Θ = 17.2°, γ = −15.5°, E = 0.37, V = 12.1 m/s),
//! K = 8, f_w = 20, N_t = 400, 3 beats: 960 markers at the end.

use std::time::Instant;
use wingbeat::model::Kinematics;
use wingbeat::model::{Bird, FlightCondition};
use wingbeat::wake::biot_savart::{induced_velocities, Sources};
use wingbeat::wake::{simulate, CoreModel, VortexKernel, Wake, WakeSettings};

fn timed(settings: &WakeSettings) -> (f64, Wake) {
    let t = Instant::now();
    let wake = simulate(
        &Bird::pigeon(),
        &Kinematics::TABLE_4,
        &FlightCondition::level(12.1),
        settings,
        &|_, _| {},
    )
    .expect("stable wake");
    (t.elapsed().as_secs_f64(), wake)
}

/// Pair evaluations of a run: every step, M left points × 2M sources.
fn pairs(w: &Wake) -> f64 {
    let k = w.settings.control_point_span_m.len() as f64;
    let every = w.settings.release_every;
    (0..w.settings.steps)
        .map(|n| {
            let m = k * (n / every + 1) as f64;
            2.0 * m * m
        })
        .sum()
}

fn main() {
    let arg = std::env::args().nth(1).unwrap_or_default();
    match arg.as_str() {
        "scaling" => scaling(),
        "kernel" => kernel(),
        _ => default_runs(arg.parse().unwrap_or(3usize).max(1)),
    }
}

fn default_runs(repeats: usize) {
    let settings = WakeSettings::default();
    let mut times = Vec::new();
    let mut last = None;
    for i in 0..repeats {
        let (s, wake) = timed(&settings);
        println!("run {i}: {s:.3} s wall, {} markers", wake.markers.len());
        times.push(s);
        last = Some(wake);
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    println!(
        "median {median:.3} s wall on {} rayon threads",
        rayon::current_num_threads()
    );
    if let Some(w) = last {
        let p = pairs(&w);
        println!(
            "{:.3e} pair evaluations, {:.2} ns per pair (wall)",
            p,
            median * 1e9 / p
        );
        for r in &w.rms {
            println!(
                "beat {}: rms [{:.4}, {:.4}, {:.4}] m, radius {:.4} m, distortion {:.4} m, change {:?}",
                r.beat,
                r.rms_m[0],
                r.rms_m[1],
                r.rms_m[2],
                r.rms_radius_m,
                r.rms_distortion_m,
                r.relative_change
            );
        }
        println!(
            "core radius {:.4} m, dt {:.3e} s, model converged {}, max bound circulation {:.4} m²/s",
            w.settings.core.radius_m,
            w.settings.time_step_s,
            w.model.converged,
            w.model.max_bound_circulation_m2_s
        );
    }
}

fn scaling() {
    println!("beats  K  markers  pairs      wall_s  ns/pair");
    for (beats, k) in [(1, 8), (2, 8), (3, 8), (6, 8), (3, 4), (3, 16)] {
        let s = WakeSettings {
            beats,
            control_points: k,
            ..WakeSettings::default()
        };
        let (t, w) = timed(&s);
        let p = pairs(&w);
        println!(
            "{beats:>5} {k:>2} {:>8}  {p:.3e}  {t:>6.3}  {:.2}",
            w.markers.len(),
            t * 1e9 / p
        );
    }
}

fn kernel() {
    let n = 960;
    for kernel in [
        VortexKernel::Segment,
        VortexKernel::Point,
        VortexKernel::RadialBlob,
    ] {
        let mut s = Sources::new(CoreModel {
            radius_m: 0.025,
            kernel,
        });
        let mut targets = Vec::new();
        for i in 0..n {
            let a = i as f64 * 0.37;
            let p = [-(i as f64) * 0.003, a.sin() * 0.3, a.cos() * 0.1];
            s.push(p, [0.01 * a.cos(), 0.002, 0.01 * a.sin()], 0.3);
            if i % 2 == 0 {
                targets.push(p);
            }
        }
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let reps = 200;
            let start = Instant::now();
            pool.install(|| {
                for _ in 0..reps {
                    std::hint::black_box(induced_velocities(&s, &targets));
                }
            });
            let el = start.elapsed().as_secs_f64();
            println!(
                "{kernel:?}, {threads} thread(s): {:.2} ns per pair (wall)",
                el * 1e9 / (reps * n * targets.len()) as f64
            );
        }
    }
}
