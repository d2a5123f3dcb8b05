//! Run time of the table-driven form against straight-line code, in one run: a 12-joint
//! serial chain's `inverse_dynamics` (under `BIG`: the `let` form) and
//! `coriolis_matrix` (the register form) as `kidym::model!` generates them, and the same
//! programs encoded as tapes (`kidym::compiler::emit::encode`) run by
//! `kidym::runtime::tape::run` — the evaluator generated code calls for big functions — on
//! the same random states. The ratio is what a function pays for being table-driven.
//!
//! `cargo bench --bench tape` (add `-- --warm-up-time 1 --measurement-time 5` for a
//! quicker run).

#[path = "../tests/common/mod.rs"]
mod common;

use common::{Rng, chain::serial_chain, random_state};
use criterion::{Criterion, criterion_group, criterion_main};
use kidym::runtime::{Jet, Scalar, tape};
use std::hint::black_box;

kidym::model!("benches/data/chain12.toml");

const N: usize = 12;

/// A tape of one of the chain's functions, with its register file and output buffer.
struct Taped {
    encoded: kidym::compiler::emit::Encoded,
    outputs: usize,
}

impl Taped {
    fn new(model: &kidym::compiler::Compiled, name: &str) -> Self {
        let f = model.function(name).expect("the chain has it");
        Taped {
            encoded: kidym::compiler::emit::encode(&f.program),
            outputs: f.program.outputs.len(),
        }
    }
    fn run<S: Scalar>(&self, inputs: &[S], regs: &mut [S], out: &mut [S]) {
        tape::run(&self.encoded.tape(), inputs, regs, &mut out[..self.outputs]);
    }
}

fn bench(c: &mut Criterion) {
    let text = include_str!("data/chain12.toml");
    assert_eq!(
        text,
        serial_chain(N),
        "benches/data/chain12.toml is serial_chain(12)"
    );
    let model = kidym::compiler::compile("chain12.toml", text).expect("the chain compiles");
    // the macro's forms: `let` and registers, not tapes
    for name in ["inverse_dynamics", "coriolis_matrix"] {
        let driven = kidym::compiler::emit::is_table_driven(&model, name);
        assert_eq!(driven, Some(false), "{name}");
    }
    let id = Taped::new(&model, "inverse_dynamics");
    let cor = Taped::new(&model, "coriolis_matrix");
    let mut rng = Rng::new(7);
    let states: Vec<_> = (0..256).map(|_| random_state(&mut rng, N)).collect();
    let arr = |v: &[f64]| -> [f64; N] { core::array::from_fn(|i| v[i]) };
    let mut regs = vec![0.0; id.encoded.registers.max(cor.encoded.registers)];
    let mut out = vec![0.0; N * N];
    // the two forms agree to the bit (else the comparison is void)
    for (t, q, qd, qdd) in &states {
        let s = chain12::inverse_dynamics(*t, &arr(q), &arr(qd), &arr(qdd));
        let inputs: Vec<f64> = [vec![*t], q.clone(), qd.clone(), qdd.clone()].concat();
        id.run(&inputs, &mut regs, &mut out);
        assert_eq!(
            s.map(f64::to_bits)[..],
            out[..N].iter().map(|x| x.to_bits()).collect::<Vec<_>>()[..]
        );
    }
    let mut group = c.benchmark_group("tape_vs_straight_line");
    let mut k = 0;
    let mut next = || {
        k = (k + 1) % states.len();
        &states[k]
    };
    group.bench_function("inverse_dynamics_12_straight_line", |b| {
        b.iter(|| {
            let (t, q, qd, qdd) = next();
            chain12::inverse_dynamics(black_box(*t), &arr(q), &arr(qd), &arr(qdd))
        });
    });
    let inputs: Vec<Vec<f64>> = states
        .iter()
        .map(|(t, q, qd, qdd)| [vec![*t], q.clone(), qd.clone(), qdd.clone()].concat())
        .collect();
    let mut j = 0;
    group.bench_function("inverse_dynamics_12_tape", |b| {
        b.iter(|| {
            j = (j + 1) % inputs.len();
            id.run(black_box(&inputs[j]), &mut regs, &mut out);
            out[0]
        });
    });
    let jet = |x: f64| Jet::new(x, 0.5 * x, -0.25 * x);
    let jets: Vec<Vec<Jet>> = inputs
        .iter()
        .map(|v| v.iter().map(|&x| jet(x)).collect())
        .collect();
    let arr_j = |v: &[Jet], k: usize| -> [Jet; N] { core::array::from_fn(|i| v[1 + k * N + i]) };
    let mut jregs = vec![Jet::cst(0.0); id.encoded.registers];
    let mut jout = vec![Jet::cst(0.0); N];
    group.bench_function("inverse_dynamics_12_straight_line_jets", |b| {
        b.iter(|| {
            j = (j + 1) % jets.len();
            let v = black_box(&jets[j]);
            chain12::inverse_dynamics(v[0], &arr_j(v, 0), &arr_j(v, 1), &arr_j(v, 2))
        });
    });
    group.bench_function("inverse_dynamics_12_tape_jets", |b| {
        b.iter(|| {
            j = (j + 1) % jets.len();
            id.run(black_box(&jets[j]), &mut jregs, &mut jout);
            jout[0]
        });
    });
    let qqd: Vec<Vec<f64>> = states
        .iter()
        .map(|(_, q, qd, _)| [q.clone(), qd.clone()].concat())
        .collect();
    group.bench_function("coriolis_matrix_12_straight_line", |b| {
        b.iter(|| {
            j = (j + 1) % qqd.len();
            let v = black_box(&qqd[j]);
            chain12::coriolis_matrix(&arr(&v[..N]), &arr(&v[N..]))
        });
    });
    group.bench_function("coriolis_matrix_12_tape", |b| {
        b.iter(|| {
            j = (j + 1) % qqd.len();
            cor.run(black_box(&qqd[j]), &mut regs, &mut out);
            out[0]
        });
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
