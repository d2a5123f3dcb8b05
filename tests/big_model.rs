//! Big models through the macro in a default debug build (issue 9). A crate generated under
//! `target/` expands a serial chain with `kidym::model!` in the `test` profile (the dev
//! profile: no optimisation, full debug information for the crate that expands the model),
//! runs its `inverse_dynamics`, `mass_matrix` and `coriolis_matrix`, and the interpreter
//! must agree with each to the bit. At these sizes the biggest functions are table-driven
//! (`kidym_runtime::tape`, docs/generated-code.md): straight-line code of a million
//! instructions is more than rustc builds in reasonable time.
//!
//! The generated crate shares the workspace's target directory, lock file and profiles, so
//! the compiler and its dependencies are not built again.

mod common;

use common::chain::serial_chain;
use common::humanoid::{humanoid_joints, humanoid_urdf};
use kidym::compiler::eval::Interpreted;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The functions compared, with their argument groups.
const FUNCTIONS: [&str; 3] = ["inverse_dynamics", "mass_matrix", "coriolis_matrix"];

/// The workspace's profiles, which the generated crate must repeat to reuse its artifacts.
const PROFILES: &str = "
[profile.dev.package.kidym-compiler]
opt-level = 3
[profile.dev.package.\"*\"]
debug = false
[profile.test.package.kidym-compiler]
opt-level = 3
";

/// The state at which both back ends are evaluated.
fn state(n: usize) -> (f64, Vec<f64>, Vec<f64>, Vec<f64>) {
    let f = |s: f64| (0..n).map(move |i| (s * (i as f64 + 1.0)).sin()).collect();
    (0.3, f(0.7), f(1.3), f(2.1))
}

/// Writes a crate named `name` with `files` (path, text) and its `src/main.rs` `main`
/// (after the model's expansion) under `target/tmp`; returns its directory.
fn generated_crate(name: &str, files: &[(&str, String)], main: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(dir.join("src")).expect("creates the crate's directory");
    let manifest = format!(
        "[package]\nname = \"{}\"\nversion = \"0.1.0\"\nedition = \"2024\"\npublish = false\n\n\
         [dependencies]\nkidym = {{ path = {:?}, default-features = false }}\n\n[workspace]\n{PROFILES}",
        name.replace('_', "-"),
        root.display().to_string()
    );
    let write = |path: &str, text: &str| {
        let path = dir.join(path);
        // unchanged files keep their times, so cargo does not rebuild
        if std::fs::read_to_string(&path).ok().as_deref() != Some(text) {
            std::fs::write(&path, text).expect("writes the generated crate");
        }
    };
    write("Cargo.toml", &manifest);
    for (path, text) in files {
        write(path, text);
    }
    write(
        "src/main.rs",
        &format!("kidym::model!(\"model.toml\");\n\nfn main() {{\n{main}}}\n"),
    );
    let lock = std::fs::read_to_string(root.join("Cargo.lock")).expect("reads Cargo.lock");
    write("Cargo.lock", &lock);
    dir
}

/// Builds and runs the crate in `dir` in the test profile; the numbers it prints, as bits.
fn build_and_run(dir: &Path) -> Vec<u64> {
    let target = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("target/tmp is in target/")
        .to_path_buf();
    let out = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["run", "--quiet", "--offline", "--profile", "test"])
        .env("CARGO_TARGET_DIR", &target)
        .env("KIDYM_MANIFEST_DIR", dir)
        .current_dir(dir)
        .output()
        .expect("cargo runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "{} does not build in the test profile:\n{stderr}",
        dir.display()
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| l.parse().expect("the crate prints bits"))
        .collect()
}

/// The interpreter's bits of [`FUNCTIONS`] of `model` at [`state`].
fn interpreted(model: kidym::compiler::Compiled, n: usize) -> Vec<u64> {
    let interpreted = Interpreted::new(model);
    let (t, q, qd, qdd) = state(n);
    let args: [&[&[f64]]; 3] = [&[&[t], &q, &qd, &qdd], &[&q], &[&q, &qd]];
    let mut expected = Vec::new();
    for (name, args) in FUNCTIONS.iter().zip(args) {
        let values = interpreted.call(name, args).expect("every model has it");
        expected.extend(values.iter().map(|x| x.to_bits()));
    }
    expected
}

/// `main`'s body: prints the bits of [`FUNCTIONS`] of module `m` with `n` coordinates.
fn printing(m: &str, n: usize) -> String {
    let (t, q, qd, qdd) = state(n);
    format!(
        "let (t, q, qd, qdd) = ({t:?}, {q:?}, {qd:?}, {qdd:?});\n\
         for x in {m}::inverse_dynamics(t, &q, &qd, &qdd) {{ println!(\"{{}}\", x.to_bits()); }}\n\
         for x in {m}::mass_matrix(&q).as_flattened() {{ println!(\"{{}}\", x.to_bits()); }}\n\
         for x in {m}::coriolis_matrix(&q, &qd).as_flattened() {{ println!(\"{{}}\", x.to_bits()); }}\n"
    )
}

/// Builds and runs the generated crate for a chain of `n` joints; checks its output against
/// the interpreter's. `table_driven`: which of [`FUNCTIONS`] must be tapes.
fn compiles_and_agrees(n: usize, table_driven: [bool; 3]) {
    let text = serial_chain(n);
    let dir = generated_crate(
        &format!("big_model_{n}"),
        &[("model.toml", text.clone())],
        &printing(&format!("chain{n}"), n),
    );
    let compiled = build_and_run(&dir);
    let model =
        kidym::compiler::compile("model.toml", &text).unwrap_or_else(|d| panic!("{}", d.render()));
    for (name, tape) in FUNCTIONS.iter().zip(table_driven) {
        assert_eq!(
            kidym::compiler::emit::is_table_driven(&model, name),
            Some(tape),
            "{name} of {n} joints"
        );
    }
    assert_eq!(compiled.len(), n + 2 * n * n);
    assert_eq!(
        compiled,
        interpreted(model, n),
        "compiled and interpreted results"
    );
}

/// 32 joints: its big functions are over the budget, so the biggest become tapes
/// (`coriolis_matrix`, `forward_dynamics`, `mass_matrix`), while `inverse_dynamics`
/// (~5 000 instructions) keeps straight-line code on registers.
#[test]
fn a_chain_of_32_joints_builds_in_a_debug_build_and_agrees_with_the_interpreter() {
    compiles_and_agrees(32, [false, true, true]);
}

/// The form of each function, for chains of 12 to 200 joints: everything over `TAPE` is a
/// tape; of the rest over `BIG`, the straight-line ones stay within `MODEL_BUDGET`, none is
/// bigger than a taped one, and leaving out the smallest tape would break the budget (so no
/// function is taped that need not be).
#[test]
fn a_model_over_the_budget_tapes_its_biggest_functions_first() {
    use kidym::compiler::emit::{BIG, MODEL_BUDGET, TAPE, is_table_driven};
    let mut straight_ids = Vec::new();
    for n in [12, 16, 20, 24, 32, 48, 200] {
        let text = serial_chain(n);
        let model = kidym::compiler::compile("model.toml", &text)
            .unwrap_or_else(|d| panic!("{}", d.render()));
        let sizes: Vec<(usize, bool)> = model
            .functions
            .iter()
            .map(|f| {
                let taped = is_table_driven(&model, &f.name).expect("listed");
                (f.program.instrs.len(), taped)
            })
            .collect();
        let straight: usize = sizes
            .iter()
            .filter(|&&(s, t)| s > BIG && !t)
            .map(|&(s, _)| s)
            .sum();
        assert!(
            straight <= MODEL_BUDGET,
            "{n} joints: {straight} straight-line"
        );
        let mut smallest_tape = usize::MAX;
        for &(s, t) in &sizes {
            assert!(!t || s > BIG, "{n} joints: a tape of {s} instructions");
            assert!(s <= TAPE || t, "{n} joints: {s} instructions not taped");
            if t && s <= TAPE {
                smallest_tape = smallest_tape.min(s);
            }
        }
        let biggest_straight = sizes
            .iter()
            .filter(|&&(s, t)| s > BIG && !t)
            .map(|&(s, _)| s)
            .max()
            .unwrap_or(0);
        if smallest_tape != usize::MAX {
            assert!(biggest_straight <= smallest_tape, "{n} joints: {sizes:?}");
            assert!(
                straight + smallest_tape > MODEL_BUDGET,
                "{n} joints: the tape of {smallest_tape} would fit"
            );
        }
        let tapes: Vec<&str> = model
            .functions
            .iter()
            .filter(|f| is_table_driven(&model, &f.name) == Some(true))
            .map(|f| f.name.as_str())
            .collect();
        match n {
            12 | 16 => assert!(tapes.is_empty(), "{n} joints: {tapes:?}"),
            20 => assert_eq!(tapes, ["coriolis_matrix"]),
            32 => assert_eq!(
                tapes,
                ["mass_matrix", "coriolis_matrix", "forward_dynamics"],
                "{n} joints"
            ),
            _ => {}
        }
        if !is_table_driven(&model, "inverse_dynamics").expect("listed") {
            straight_ids.push(n);
        }
    }
    // the point of the rule: inverse dynamics stays straight-line up to 32 joints (at 48 the
    // budget runs out just before it)
    assert_eq!(straight_ids, [12, 16, 20, 24, 32]);
}

/// The requirement: 200 joints (`coriolis_matrix`: 1.31 million instructions).
#[test]
fn a_chain_of_200_joints_builds_in_a_debug_build_and_agrees_with_the_interpreter() {
    compiles_and_agrees(200, [true; 3]);
}

/// Issue 10's scale case: the 101-joint humanoid tree (`tests/common/humanoid.rs`) as a
/// `[model] urdf` model, imported and compiled by the macro, agrees with the interpreter.
#[test]
fn a_humanoid_of_101_joints_from_its_urdf_builds_and_agrees_with_the_interpreter() {
    let n = humanoid_joints(14);
    let toml = "[model]\nname = \"humanoid\"\nurdf = \"humanoid.urdf\"\n".to_string();
    let urdf = humanoid_urdf(14);
    let dir = generated_crate(
        "big_model_humanoid",
        &[("model.toml", toml.clone()), ("humanoid.urdf", urdf)],
        &printing("humanoid", n),
    );
    let compiled = build_and_run(&dir);
    let model = kidym::compiler::compile_in("model.toml", &toml, &dir)
        .unwrap_or_else(|d| panic!("{}", d.render()));
    assert_eq!(model.model.dof(), 101);
    assert_eq!(compiled.len(), n + 2 * n * n);
    assert_eq!(
        compiled,
        interpreted(model, n),
        "compiled and interpreted results"
    );
}
