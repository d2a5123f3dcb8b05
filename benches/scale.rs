//! Scale: importing and compiling a humanoid-like tree of 101 revolute joints (depth 10,
//! `tests/common/humanoid.rs`), the target being under 2 s through the CLI. In one
//! run: `kidym::compiler::urdf::import` (URDF → model text), `kidym::compiler::compile`
//! (model text → every generated function's program) at 31 and 101 joints, and both
//! together at 101 — so the ratio of the two sizes shows the growth — and the emission of
//! the 101-joint module's tokens, the rest of what `kidym::model!` does.
//!
//! `cargo bench --bench scale` (add `-- --warm-up-time 1 --measurement-time 5` for a
//! quicker run).

#[path = "../tests/common/mod.rs"]
mod common;

use common::humanoid::{humanoid_joints, humanoid_urdf};
use criterion::{Criterion, criterion_group, criterion_main};
use kidym::compiler::urdf::{self, Options};
use std::hint::black_box;

fn import(text: &str) -> String {
    match urdf::import("humanoid.urdf", text, &Options::default()) {
        Ok(m) => m.text,
        Err(d) => panic!("{}", d.render()),
    }
}

fn compile(model: &str) -> kidym::compiler::Compiled {
    kidym::compiler::compile("humanoid.toml", model).unwrap_or_else(|d| panic!("{}", d.render()))
}

fn scale(c: &mut Criterion) {
    let mut group = c.benchmark_group("humanoid");
    group.sample_size(10);
    for limbs in [4, 14] {
        let n = humanoid_joints(limbs);
        let urdf = humanoid_urdf(limbs);
        let model = import(&urdf);
        if limbs == 14 {
            group.bench_function(format!("import_{n}_joints"), |b| {
                b.iter(|| import(black_box(&urdf)));
            });
        }
        group.bench_function(format!("compile_{n}_joints"), |b| {
            b.iter(|| compile(black_box(&model)));
        });
        if limbs == 14 {
            group.bench_function(format!("import_and_compile_{n}_joints"), |b| {
                b.iter(|| compile(&import(black_box(&urdf))));
            });
            // what `kidym::model!` does besides: the module's tokens (tapes included)
            let compiled = compile(&model);
            let runtime: kidym::compiler::emit::TokenStream =
                "::kidym::runtime".parse().expect("a path");
            group.bench_function(format!("emit_{n}_joints"), |b| {
                b.iter(|| kidym::compiler::emit::module(black_box(&compiled), None, &runtime));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, scale);
criterion_main!(benches);
