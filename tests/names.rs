//! Whatever `check` accepts, the macro compiles: a model whose names sit next to the
//! reserved ones of `model/names.rs` (lower-case forms of generated items and prelude
//! variants, the emitter's `s_q`/`c_q`, generated function and argument names, bodies,
//! points and drives named like generated items) expands to a module that builds, and its
//! functions agree with the interpreter.

use kidym::runtime::Model as _;

kidym::model!("tests/data/names_near_reserved.toml");

#[test]
fn names_next_to_the_reserved_ones_compile() {
    assert_eq!(
        near_reserved::COORDINATES,
        [
            "q", "s_q", "c_q", "none", "dof", "Model_", "points", "arr", "qd"
        ]
    );
    assert_eq!(near_reserved::BODIES[0], "DOF");
    assert_eq!(near_reserved::POINTS, ["None"]);
    let q: [f64; 9] = std::array::from_fn(|i| 0.1 * i as f64 - 0.3);
    let qd: [f64; 9] = std::array::from_fn(|i| 0.05 * i as f64);
    let qdd: [f64; 9] = std::array::from_fn(|i| 0.2 - 0.03 * i as f64);
    let compiled = near_reserved::inverse_dynamics(0.0, &q, &qd, &qdd);
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data/names_near_reserved.toml"),
    )
    .unwrap();
    let c = kidym::compiler::compile("names_near_reserved.toml", &text).unwrap();
    let interpreted = kidym::compiler::eval::Interpreted::new(c);
    let mut drives = [0.0; 9];
    interpreted.inverse_dynamics(0.0, &q, &qd, &qdd, &mut drives);
    assert_eq!(compiled, drives);
}
