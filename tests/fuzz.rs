//! A mutation fuzzer of the project's own (issue 9 item 20): mutants of the shipped, test
//! and malformed models go through `check` (compile, and render the message of a refusal),
//! the whole of `expand` (emitted, parsed by syn and formatted by prettyplease, which the
//! test profile optimises for it: Cargo.toml) and the interpreter (every function's program
//! on a state, every IK configuration on a pose) — every mutant that check accepts — in
//! worker subprocesses under a memory limit and a per-input time limit. It fails on a
//! panic, a signal or abort, a hang, or a model that compiles but cannot be expanded.
//!
//! CI runs 5 000 mutants of seed 1 on two workers (`KIDYM_FUZZ_MUTANTS`, `KIDYM_FUZZ_SEED`
//! change them). A longer run for developers is described in docs/fuzzing.md; every
//! finding's input is saved under `target/fuzz-findings/` to reproduce it. The mutator and
//! the workers are `tests/common/fuzzing.rs`, shared with the URDF fuzzer.

#[path = "common/fuzzing.rs"]
mod fuzzing;

use fuzzing::{Campaign, Mutator};
use kidym::compiler::{compile, emit, eval::Interpreted};
use kidym::runtime::Pose;

const CAMPAIGN: Campaign = Campaign {
    worker_env: "KIDYM_FUZZ_WORKER",
    worker_test: "fuzz_worker",
    mutants_env: ("KIDYM_FUZZ_MUTANTS", 5_000),
    seed_env: "KIDYM_FUZZ_SEED",
    name: "fuzz",
    accepted: "accepted by check (each expanded and interpreted)",
    // the mutants must reach the back ends, or the run tests only the validation
    accepted_at_least: (20, "compiled"),
    what: "mutants",
    finding_file: ("seed", "toml"),
};

/// The seed corpus: every model file of the repository, sorted by path.
fn corpus() -> Vec<(String, String)> {
    fuzzing::corpus(&["models", "tests/data", "tests/malformed"], "toml")
}

/// The mutator over `corpus`: a valid seed is one of `models/` and `tests/data/`.
fn mutator(corpus: &[(String, String)]) -> Mutator<'_> {
    Mutator {
        corpus,
        valid: |n| !n.starts_with("tests/malformed"),
        tokens: TOKENS,
        numbers: NUMBERS,
    }
}

/// Tokens a mutation inserts: syntax, names, sections and numbers that broke things before.
const TOKENS: &[&str] = &[
    "(",
    ")",
    "\"",
    "+",
    "-",
    "*",
    "/",
    "^",
    ",",
    "=",
    "[",
    "]",
    "{",
    "}",
    "#",
    "\n",
    "q1",
    "q2",
    "t",
    "pi",
    "tau",
    "deg(",
    "sqrt(-1)",
    "acos(2)",
    "1/0",
    "1e308",
    "1e-320",
    "0",
    "-1",
    "2^10000",
    "nan",
    "inf",
    "[[body]]\n",
    "[[element]]\n",
    "[ik]\n",
    "[[motion]]\n",
    "[limits]\n",
    "[configurations]\n",
    "parent = \"",
    "frame = \"",
    "mass = ",
    "let = {",
    "kind = \"",
    "None",
    "_",
    "é",
    "\u{0}",
    "rz(",
    "ra(0, 0, 1, ",
    "+0+0+0+0+0+0+0+0",
];

/// Numbers a mutation puts in place of a number.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "9e999",
    "nan",
    "inf",
    "\"1/0\"",
    "\"sqrt(-1)\"",
    "1e15",
    "0.5",
    "3",
    "1000000",
];

/// One input through check, expand and the interpreter: whether check accepted it, or
/// `Err` for a finding that is not a panic (a model that compiles and cannot be emitted).
fn exercise(name: &str, text: &str) -> Result<bool, String> {
    let compiled = match compile(name, text) {
        Ok(c) => c,
        Err(d) => {
            // the message must render (file, line, column, caret)
            let _ = d.render();
            return Ok(false);
        }
    };
    let runtime: emit::TokenStream = "::kidym::runtime".parse().map_err(|_| "runtime path")?;
    // `kidym expand`: the emitter's tokens, parsed by syn and formatted by prettyplease
    emit::pretty(&emit::module(&compiled, None, &runtime))
        .map_err(|e| format!("accepted by check, expand fails: {e}"))?;
    let mut slots = Vec::new();
    for f in &compiled.functions {
        let inputs: Vec<f64> = (0..f.program.inputs.len())
            .map(|i| 0.1 + 0.05 * i as f64)
            .collect();
        let mut out = vec![0.0; f.program.outputs.len()];
        f.program.run(&inputs, &mut slots, &mut out);
    }
    let interp = Interpreted::new(compiled);
    let pose = Pose {
        position: [0.5, 0.1, 0.3],
        orientation: [0.0, 1.0, 0.0, 0.0],
    };
    for k in 0..interp.configurations().len() {
        let _ = interp.ik_report(k, &pose, &[0.0; 6]);
    }
    Ok(true)
}

/// The worker subprocess (does nothing outside a fuzzing run).
#[test]
fn fuzz_worker() {
    let corpus = corpus();
    let m = mutator(&corpus);
    fuzzing::worker(&CAMPAIGN, |s, i| m.mutant(s, i), exercise);
}

#[test]
fn mutants_neither_crash_nor_hang_nor_fail_to_expand() {
    let corpus = corpus();
    let m = mutator(&corpus);
    fuzzing::drive(&CAMPAIGN, |s, i| m.mutant(s, i));
}

/// The mutator keeps to its corpus and is deterministic (a finding is reproducible from its
/// seed and index).
#[test]
fn mutants_are_reproducible() {
    let corpus = corpus();
    assert!(corpus.len() > 100, "{} seed files", corpus.len());
    let m = mutator(&corpus);
    assert_eq!(m.mutant(7, 42), m.mutant(7, 42));
    assert_ne!(m.mutant(7, 42).1, m.mutant(7, 43).1);
}
