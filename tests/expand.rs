//! `kidym expand` on a small two-link model, snapshotted: any change to the generated code
//! (an operation, an order, a name) shows up here for review. docs/generated-code.md shows
//! this output.

use std::process::Command;

#[test]
fn two_link_expands_to_readable_code() {
    let o = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["expand", "tests/data/two_link.toml"])
        .output()
        .expect("the kidym binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let code = String::from_utf8(o.stdout).expect("the generated code is UTF-8");
    // names from the mechanics: the drives, the forearm's angular velocity and acceleration
    for name in ["let M1 =", "let M2 =", "let w_fore_z =", "let dw_fore_z ="] {
        assert!(code.contains(name), "no `{name}` in\n{code}");
    }
    insta::assert_snapshot!(code);
}

/// The same file through the macro: the snapshotted code compiles and computes the two-link
/// arm's gravity-free static drive values (zero) and its inertia term.
mod through_the_macro {
    kidym::model!("tests/data/two_link.toml");

    #[test]
    fn drives_of_the_two_link_arm() {
        let at_rest = two_link::inverse_dynamics(0.0, &[0.3, -0.4], &[0.0; 2], &[0.0; 2]);
        // gravity along −z, joints about z: no static load
        assert_eq!(at_rest, [0.0, 0.0]);
        // q̈2 = 1 rad/s² alone: M2 = I_zz(fore about its joint) = 1 kg · (0.2 m)² (a point
        // mass: no inertia given)
        let m = two_link::inverse_dynamics(0.0, &[0.0, 0.0], &[0.0; 2], &[0.0, 1.0]);
        assert!((m[1] - 0.04).abs() < 1e-15, "{m:?}");
    }
}
