//! The full comparison on the welder's spiral (`models/welder.toml`), 10 000 samples, every
//! configuration side by side: IK with exact rates (jets) + inverse dynamics + power +
//! quadrature, through the generated code and through the interpreter. Criterion reports
//! configuration-samples per second (8 configurations × 10 001 samples per iteration; two
//! configurations leave a joint range at t = 3.744 s of 4 s and stop there).
//!
//! `cargo bench --bench compare`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kidym::compare::{Options, compare};
use kidym::compiler::eval::Interpreted;
use std::hint::black_box;

kidym::model!("models/welder.toml");

fn comparison(c: &mut Criterion) {
    let options = Options {
        samples: 10_001,
        ..Options::default()
    };
    let motion = welder::motion("spiral").expect("the spiral");
    let mut group = c.benchmark_group("welder_spiral_10000_samples");
    group.throughput(Throughput::Elements(8 * 10_001));
    group.sample_size(20);
    group.bench_function("generated", |b| {
        b.iter(|| compare(&welder::Model, black_box(&motion), &options))
    });
    let interp = Interpreted::new(
        kidym::compiler::compile_file(std::path::Path::new("models/welder.toml")).unwrap(),
    );
    let im = interp.motion("spiral").unwrap();
    group.sample_size(10);
    group.bench_function("interpreter", |b| {
        b.iter(|| compare(&interp, black_box(&im), &options))
    });
    group.finish();
}

criterion_group!(benches, comparison);
criterion_main!(benches);
