//! A mutation fuzzer of `kidym import`: mutants of the repository's URDFs
//! (`tests/data/urdf/`, `tests/malformed_urdf/`) go through the importer (and the rendering
//! of its refusal), and every URDF it imports goes through `check` — an imported model that
//! check refuses is a finding, since `import` promises a model check accepts, except for
//! numbers whose constants overflow f64, which `kidym import` refuses with check's message
//! located in the URDF — and the interpreter (every function's program on one state). The mutator and the supervised
//! worker subprocesses are `tests/common/fuzzing.rs`, shared with `tests/fuzz.rs`.
//!
//! CI runs 600 mutants of seed 1 (`KIDYM_FUZZ_URDF_MUTANTS`, `KIDYM_FUZZ_URDF_SEED`);
//! docs/fuzzing.md.

#[path = "common/fuzzing.rs"]
mod fuzzing;

use fuzzing::{Campaign, Mutator};
use kidym::compiler::{compile, urdf};

const CAMPAIGN: Campaign = Campaign {
    worker_env: "KIDYM_FUZZ_URDF_WORKER",
    worker_test: "fuzz_urdf_worker",
    mutants_env: ("KIDYM_FUZZ_URDF_MUTANTS", 600),
    seed_env: "KIDYM_FUZZ_URDF_SEED",
    name: "fuzz_urdf",
    accepted: "imported (each checked and interpreted)",
    // the mutants must get through the importer, or the run tests only the XML reader
    accepted_at_least: (10, "were imported"),
    what: "URDF mutants",
    finding_file: ("urdf-seed", "urdf"),
};

/// Tokens a mutation inserts: XML syntax, URDF elements and attributes, entities and DTDs
/// (the XML reader must refuse them without expanding), and awkward characters.
const TOKENS: &[&str] = &[
    "<",
    ">",
    "/>",
    "\"",
    "'",
    "=",
    "&amp;",
    "&#0;",
    "&#x10FFFF;",
    "&undefined;",
    "<!--",
    "-->",
    "<![CDATA[",
    "]]>",
    "<!DOCTYPE robot [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;\">]>",
    "<?xml version=\"1.0\"?>",
    "<robot name=\"r\">",
    "</robot>",
    "<link name=\"extra\"/>",
    "<joint name=\"j\" type=\"revolute\"><parent link=\"extra\"/><child link=\"extra\"/></joint>",
    "<mimic joint=\"",
    "<limit lower=\"1\" upper=\"-1\"/>",
    "<inertia ixx=\"-1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>",
    "<mass value=\"",
    "<origin xyz=\"",
    "<axis xyz=\"0 0 0\"/>",
    "type=\"fixed\"",
    "type=\"prismatic\"",
    "type=\"floating\"",
    "multiplier=\"",
    " nan",
    " inf",
    " 1e308",
    "é",
    "\u{0}",
    "\n",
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
    "1e15",
    "0.5",
    "3",
    "1 2",
    "1e200 1e200 0",
];

fn corpus() -> Vec<(String, String)> {
    fuzzing::corpus(&["tests/data/urdf", "tests/malformed_urdf"], "urdf")
}

/// The mutator over `corpus`: a valid seed is a URDF of `tests/data/urdf/` other than the
/// nameless `ur3.urdf`.
fn mutator(corpus: &[(String, String)]) -> Mutator<'_> {
    Mutator {
        corpus,
        valid: |n| n.starts_with("tests/data/urdf") && !n.ends_with("ur3.urdf"),
        tokens: TOKENS,
        numbers: NUMBERS,
    }
}

/// One URDF through import, check and the interpreter: whether it was imported, or `Err`
/// for an imported model that check refuses.
fn exercise(name: &str, text: &str) -> Result<bool, String> {
    let mapped = match urdf::import(name, text, &urdf::Options::default()) {
        Ok(m) => m,
        Err(d) => {
            let _ = d.render();
            return Ok(false);
        }
    };
    let compiled = match compile("imported.toml", &mapped.text) {
        Ok(c) => c,
        // numbers whose constants overflow f64 (a mass of 1e308): check refuses them, and
        // `kidym import` gives that refusal located in the URDF (tests/urdf/errors.rs)
        Err(d) if d.render().contains("fold to a value that is not finite") => return Ok(false),
        Err(d) => {
            return Err(format!(
                "imported, but check refuses the model: {}",
                d.render().lines().next().unwrap_or("")
            ));
        }
    };
    let mut slots = Vec::new();
    for f in &compiled.functions {
        let inputs: Vec<f64> = (0..f.program.inputs.len())
            .map(|i| 0.1 + 0.05 * i as f64)
            .collect();
        let mut out = vec![0.0; f.program.outputs.len()];
        f.program.run(&inputs, &mut slots, &mut out);
    }
    Ok(true)
}

/// The worker subprocess (does nothing outside a fuzzing run).
#[test]
fn fuzz_urdf_worker() {
    let corpus = corpus();
    let m = mutator(&corpus);
    fuzzing::worker(&CAMPAIGN, |s, i| m.mutant(s, i), exercise);
}

#[test]
fn urdf_mutants_neither_crash_nor_hang_nor_import_what_check_refuses() {
    let corpus = corpus();
    let m = mutator(&corpus);
    fuzzing::drive(&CAMPAIGN, |s, i| m.mutant(s, i));
}

/// The mutator is deterministic over this corpus.
#[test]
fn urdf_mutants_are_reproducible() {
    let corpus = corpus();
    assert!(corpus.len() >= 30, "{} seed files", corpus.len());
    let m = mutator(&corpus);
    assert_eq!(m.mutant(7, 42), m.mutant(7, 42));
    assert_ne!(m.mutant(7, 42).1, m.mutant(7, 43).1);
}
