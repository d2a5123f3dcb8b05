//! The full comparison on the welder's spiral (`models/welder.toml`), 10 000 samples, every
//! configuration side by side: IK with exact rates (jets) + inverse dynamics + power +
//! quadrature, through the generated code and through the interpreter. Criterion reports
//! configuration-samples per second (8 configurations × 10 001 samples per iteration; two
//! configurations leave a joint range at t = 3.744 s of 4 s and stop there).
//!
//! Beside it, the lever not yet wired into the comparison: the generated `ik_all` on the
//! spiral's poses on `Jet`, one sample per call, against `JetLanes`, four samples per call
//! (a cost measurement only: the generated selects take lane 0's way for all four lanes,
//! so the lanes' results are not yet each sample's — docs/architecture.md).
//!
//! `cargo bench --bench compare`

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use kidym::compare::{Options, compare};
use kidym::compiler::eval::Interpreted;
use kidym::runtime::motion::ToolMotion;
use kidym::runtime::{Jet, JetLanes, Pose};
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

fn ik_on_lanes(c: &mut Criterion) {
    let motion = welder::motion("spiral").expect("the spiral");
    let n = 4096;
    let at = |k: usize| motion.duration() * k as f64 / (n - 1) as f64;
    let poses: Vec<Pose<Jet>> = (0..n)
        .map(|k| motion.pose(Jet::variable(at(k))).expect("a pose"))
        .collect();
    let lanes: Vec<Pose<JetLanes>> = poses
        .chunks(4)
        .map(|c| {
            Pose::from_array(std::array::from_fn(|i| {
                JetLanes::from_jets(std::array::from_fn(|k| c[k].to_array()[i]))
            }))
        })
        .collect();
    let hints = [[0.0; 6]; 8];
    let mut group = c.benchmark_group("welder_spiral_ik_all_4096_poses");
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function("jets", |b| {
        b.iter(|| {
            for p in &poses {
                let _ = black_box(welder::ik_all(black_box(p), &hints));
            }
        })
    });
    group.bench_function("jet_lanes", |b| {
        b.iter(|| {
            for p in &lanes {
                let _ = black_box(welder::ik_all(black_box(p), &hints));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, comparison, ik_on_lanes);
criterion_main!(benches);
