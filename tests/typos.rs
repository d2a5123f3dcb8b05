//! Typos a new user makes, and the messages they get (issue 9): a transform in the wrong
//! case, a unit glued to a number, degrees written as radians (a warning), integers beyond
//! TOML's 64-bit range (one message for both signs).

use kidym::compiler::compile;
use kidym::compiler::model::Diagnostics;

const TWO_LINK: &str = include_str!("data/two_link.toml");

/// The two-link model with its second frame replaced.
fn with_frame(frame: &str) -> String {
    TWO_LINK.replace("frame = \"tx(l1) rz(q2)\"", &format!("frame = \"{frame}\""))
}

fn error(text: &str) -> String {
    match compile("two_link.toml", text) {
        Ok(_) => panic!("compiled:\n{text}"),
        Err(d) => d.render(),
    }
}

fn warnings(text: &str) -> String {
    let c = compile("two_link.toml", text).unwrap_or_else(|d| panic!("{}", d.render()));
    Diagnostics::new("two_link.toml", text, c.model.warnings.clone()).render_warnings()
}

#[test]
fn a_transform_in_upper_case_suggests_its_lower_case() {
    let err = error(&with_frame("tx(l1) Rz(q2)"));
    assert!(err.contains("did you mean `rz`?"), "{err}");
}

#[test]
fn degrees_glued_to_a_number_suggest_deg() {
    for written in ["90deg", "90 deg", "90°"] {
        let err = error(&with_frame(&format!("tx(l1) rz(q2 + {written})")));
        assert!(
            err.contains("write deg(90) for 90 degrees"),
            "{written}: {err}"
        );
    }
    insta::assert_snapshot!(
        "typo_degrees_glued",
        error(&with_frame("tx(l1) rz(q2 + 90deg)"))
    );
    let err = error(&with_frame("tx(l1) rz(q2 + 2pi)"));
    assert!(err.contains("2*pi"), "{err}");
}

#[test]
fn a_constant_angle_over_a_turn_is_a_warning() {
    let w = warnings(&with_frame("tx(l1) rz(q2 + 90)"));
    assert!(
        w.starts_with("warning: the constant angle of `rz` is 90 rad"),
        "{w}"
    );
    insta::assert_snapshot!("typo_angle_over_a_turn", w);
    // offsets of up to a whole turn are ordinary
    for fine in [
        "rz(q2 + pi)",
        "rz(q2 - 2*pi)",
        "rz(-pi/2) rz(q2)",
        "rz(q2 + deg(90))",
    ] {
        let w = warnings(&with_frame(&format!("tx(l1) {fine}")));
        assert!(w.is_empty(), "{fine}: {w}");
    }
    // shifts are lengths: long ones are fine
    assert!(warnings(&with_frame("tx(90) rz(q2)")).is_empty());
}

#[test]
fn a_huge_constant_angle_is_written_short() {
    // 1e308 rad (an `rpy` of a URDF) was written with 309 digits and `= inf°`
    let w = warnings(&with_frame("tx(l1) rz(q2 + 1e308)"));
    assert!(
        w.starts_with("warning: the constant angle of `rz` is 1e308 rad (1.5915e307 turns)"),
        "{w}"
    );
    assert!(!w.contains("inf") && w.len() < 600, "{w}");
}

#[test]
fn the_shipped_models_have_no_warnings() {
    for m in ["models/puma560.toml", "models/welder.toml"] {
        let text = std::fs::read_to_string(m).unwrap();
        let c = compile(m, &text).unwrap();
        assert!(c.model.warnings.is_empty(), "{m}: {:?}", c.model.warnings);
    }
}

#[test]
fn kidym_check_prints_warnings_and_succeeds() {
    let path = std::env::temp_dir().join(format!("kidym-typos-{}.toml", std::process::id()));
    std::fs::write(&path, with_frame("tx(l1) rz(q2 + 90)")).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    let _ = std::fs::remove_file(&path);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("warning: the constant angle"), "{err}");
}

#[test]
fn integers_beyond_64_bits_get_one_message_for_both_signs() {
    let big = TWO_LINK.replace("l1 = 0.5", "l1 = 9223372036854775808");
    let small = TWO_LINK.replace("l1 = 0.5", "l1 = -9223372036854775809");
    let (b, s) = (error(&big), error(&small));
    for (e, digits) in [(&b, "9223372036854775808"), (&s, "-9223372036854775809")] {
        assert!(
            e.contains(&format!(
                "integer `{digits}` is outside the range of a TOML integer"
            )),
            "{e}"
        );
        assert!(
            e.contains(&format!("write it as a float: {digits}.0")),
            "{e}"
        );
    }
    insta::assert_snapshot!("typo_integer_out_of_range", s);
    // the largest integer still is one
    let max = TWO_LINK.replace("l1 = 0.5", "l1 = 9223372036854775807");
    assert!(compile("two_link.toml", &max).is_ok());
}
