//! The macro rebuilds when the URDF changes: `tests/urdf_rebuild` (a workspace member, so
//! its build reuses the compiler's artifacts) is built with `KIDYM_MANIFEST_DIR` pointing at
//! a copy of its model and URDF under the target directory; the copy's URDF is changed (a
//! link length and a mass) and the crate run again by cargo, which must rebuild it: the
//! printed values follow the URDF, each equal to the interpreter's on that URDF.

use crate::common::cargo::{member, succeeds};
use kidym::compiler::eval::Interpreted;
use kidym::runtime::Model as _;
use std::path::{Path, PathBuf};

const STATE: ([f64; 2], [f64; 2], [f64; 2]) = ([0.3, -0.7], [0.5, 1.1], [-0.4, 0.9]);

fn crate_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/urdf_rebuild")
}

/// `cargo run` of the crate with its model read from `dir`: the printed numbers.
fn run(dir: &Path) -> Vec<f64> {
    let mut cmd = member("run", "kidym-urdf-rebuild");
    cmd.env("KIDYM_MANIFEST_DIR", dir);
    succeeds(cmd, "the crate does not build or run")
        .lines()
        .map(|l| l.parse().unwrap_or_else(|e| panic!("`{l}`: {e}")))
        .collect()
}

/// The interpreter's inverse dynamics and tool position at [`STATE`], from the files in `dir`.
fn interpreted(dir: &Path) -> Vec<f64> {
    let c = kidym::compiler::compile_file(&dir.join("arm.toml"))
        .unwrap_or_else(|d| panic!("{}", d.render()));
    let m = Interpreted::new(c);
    let (q, qd, qdd) = STATE;
    let mut tau = vec![0.0; 2];
    m.inverse_dynamics(0.0, &q, &qd, &qdd, &mut tau);
    let pose = m.call("forward_kinematics", &[&q]).unwrap();
    tau.extend_from_slice(&pose[..3]);
    tau
}

#[test]
fn cargo_rebuilds_the_macro_when_the_urdf_changes() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("urdf-rebuild");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(crate_dir().join("arm.toml"), dir.join("arm.toml")).unwrap();
    let urdf = std::fs::read_to_string(crate_dir().join("arm.urdf")).unwrap();
    // the elbow 0.5 m out and the forearm 1 kg, as shipped; then 0.65 m and 1.8 kg
    let (length, mass) = ("<origin xyz=\"0.5 0 0\"/>", "<mass value=\"1\"/>");
    assert!(urdf.contains(length) && urdf.contains(mass));
    let changed = urdf
        .replace(length, "<origin xyz=\"0.65 0 0\"/>")
        .replace(mass, "<mass value=\"1.8\"/>");
    let mut seen = Vec::new();
    for text in [&urdf, &changed, &urdf] {
        std::fs::write(dir.join("arm.urdf"), text).unwrap();
        let printed = run(&dir);
        assert_eq!(printed.len(), 5, "{printed:?}");
        // the generated code and the interpreter agree bit for bit (tests/bit_for_bit.rs)
        assert_eq!(
            printed,
            interpreted(&dir),
            "the build does not follow the URDF"
        );
        seen.push(printed);
    }
    assert_ne!(seen[0], seen[1], "changing the URDF changed nothing");
    assert_eq!(seen[0], seen[2]);
    // the tool is at the forearm's frame, the elbow: x = l1·cos q1 in the base's xz-plane
    let x = |l: f64| l * STATE.0[0].cos();
    assert!((seen[0][2] - x(0.5)).abs() < 1e-15 && (seen[1][2] - x(0.65)).abs() < 1e-15);
}
