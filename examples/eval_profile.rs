//! Profiling driver: `cargo run --release --example eval_profile -- N_J N_T EVALS [SECONDS [METHOD]]`.
//!
//! Runs `EVALS` evaluations of the thesis Table 4 pigeon wingbeat (full model,
//! V = 12.1 m/s) at `N_J × N_T`, for `valgrind --tool=callgrind` (instructions
//! per evaluation), then, if `SECONDS` is given (0 for none), reports the median µs per
//! evaluation over batches for that long. `METHOD` is the momentum iteration:
//! `broyden` (the default), `newton` (the opt-in Newton start) or
//! `reference` (the previous kernel, with Broyden's iteration).

use std::hint::black_box;
use std::time::{Duration, Instant};
use wingbeat::model::momentum::MomentumMethod;
use wingbeat::model::Kinematics;
use wingbeat::model::{Bird, EvalOptions, FlightCondition, Kernel, Resolution, WingModel};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: f64| args.get(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let resolution = Resolution {
        elements: arg(1, 32.0) as usize,
        timesteps: arg(2, 400.0) as usize,
    };
    let evals = arg(3, 10.0) as usize;
    let seconds = arg(4, 0.0);
    let model = WingModel::new(&Bird::pigeon(), resolution).unwrap();
    let model = match args.get(5).map(String::as_str) {
        None | Some("broyden") => model,
        Some("newton") => model.with_momentum(MomentumMethod::Newton),
        Some("reference") => model.with_kernel(Kernel::Reference),
        Some(other) => panic!("METHOD is newton, broyden or reference, not {other}"),
    };
    let kin = Kinematics::TABLE_4;
    let cond = FlightCondition::level(12.1);
    let options = EvalOptions::default();
    let mut passes = 0;
    for _ in 0..evals {
        passes =
            black_box(model.evaluate(black_box(&kin), &cond, &options).unwrap()).momentum_passes;
    }
    if seconds > 0.0 {
        let batch = (200_000 / (resolution.elements * resolution.timesteps)).max(1) * 2;
        let mut means = Vec::new();
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs_f64(seconds) || means.len() < 5 {
            let t = Instant::now();
            for _ in 0..batch {
                black_box(model.evaluate(black_box(&kin), &cond, &options).unwrap());
            }
            means.push(t.elapsed().as_secs_f64() * 1e6 / batch as f64);
        }
        means.sort_by(f64::total_cmp);
        println!(
            "{}x{}: median {:.2} µs, best {:.2} µs per evaluation ({} batches of {batch}; {passes} passes)",
            resolution.elements,
            resolution.timesteps,
            means[means.len() / 2],
            means[0],
            means.len()
        );
    } else {
        println!("{evals} evaluations, {passes} passes each");
    }
}
