//! `cargo bench --bench eval`: one 32 × 400 inverse dynamic evaluation with
//! each kernel (`Kernel::Fast`, the default, and `Kernel::Reference`), and
//! the exact gradient, in one criterion group so they run side by side.
//! `cargo run --release --example kernel_speed` reports the ratios.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use wingbeat::model::Kinematics;
use wingbeat::model::{Bird, EvalOptions, FlightCondition, Kernel, Resolution, WingModel};

fn eval(c: &mut Criterion) {
    let kin = Kinematics::TABLE_4;
    let cond = FlightCondition::level(12.1);
    let options = EvalOptions::default();
    let mut group = c.benchmark_group("eval_32x400_table4");
    for (name, kernel) in [("fast", Kernel::Fast), ("reference", Kernel::Reference)] {
        let model = WingModel::new(&Bird::pigeon(), Resolution::default())
            .unwrap()
            .with_kernel(kernel);
        group.bench_function(name, |b| {
            b.iter(|| {
                model
                    .evaluate(black_box(&kin), black_box(&cond), &options)
                    .unwrap()
            })
        });
    }
    let model = WingModel::new(&Bird::pigeon(), Resolution::default()).unwrap();
    group.bench_function("gradient", |b| {
        b.iter(|| {
            model
                .evaluate_with_gradient(black_box(&kin), black_box(&cond), &options)
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, eval);
criterion_main!(benches);
