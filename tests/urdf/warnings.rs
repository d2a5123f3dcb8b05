//! Warnings of a `[model] urdf` model point where the user wrote the thing warned about:
//! into the TOML for its own tables (not one line down, past the coordinates spliced in
//! after `[model]`), into the URDF for a frame it gives (the `rpy` number, not a line of
//! the spliced text). The rendered messages are insta snapshots.

use std::path::Path;
use std::process::Command;

const URDF: &str = r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="base_link"/>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/>
    <child link="upper"/>
    <origin xyz="0 0 0.1" rpy="0 0 7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="2"/>
  </joint>
</robot>
"#;

const TOML: &str = r#"# an arm from arm.urdf, with a tool body of its own
[model]
name = "arm"
urdf = "arm.urdf"

[[body]]
name = "tool"
parent = "upper"
frame = "tz(0.4) ry(9)"
mass = 0.5
"#;

/// 1-based line and column of the first `needle` in `text`, after `after`.
fn line_col(text: &str, after: &str, needle: &str) -> (usize, usize) {
    let at = text.find(after).unwrap() + text[text.find(after).unwrap()..].find(needle).unwrap();
    let line = text[..at].matches('\n').count() + 1;
    let col = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

#[test]
fn warnings_point_into_the_toml_and_into_the_urdf() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("urdf-warnings");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("arm.urdf"), URDF).unwrap();
    std::fs::write(dir.join("arm.toml"), TOML).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["check", "arm.toml"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    // where the angles are, found in the texts themselves
    let (l, c) = line_col(TOML, "frame", "9");
    assert!(err.contains(&format!("--> arm.toml:{l}:{c}\n")), "{err}");
    assert_eq!((l, c), (9, 21));
    let (l, c) = line_col(URDF, "<joint", "7\"");
    assert!(err.contains(&format!("--> arm.urdf:{l}:{c}\n")), "{err}");
    assert_eq!((l, c), (14, 36));
    insta::assert_snapshot!(err);
    // the library says the same: the model file's warnings, then the URDF's
    let c = kidym::compiler::compile_file(&dir.join("arm.toml")).unwrap();
    let files: Vec<&str> = c.warnings.iter().map(|d| d.file.as_str()).collect();
    assert!(
        files[0].ends_with("arm.toml") && files[1].ends_with("arm.urdf"),
        "{files:?}"
    );
    assert_eq!(
        c.warnings[1].line_col(c.warnings[1].list[0].span.clone().unwrap().start),
        (14, 36)
    );
}

/// Errors were mapped back before (the spliced coordinates' line taken out): one in the
/// TOML after `[model]` points at its own line.
#[test]
fn an_error_after_the_model_table_points_at_its_line() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("urdf-warnings-error");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("arm.urdf"), URDF).unwrap();
    let bad = TOML.replace("parent = \"upper\"", "parent = \"uper\"");
    std::fs::write(dir.join("arm.toml"), &bad).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["check", "arm.toml"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    let (l, c) = line_col(&bad, "parent", "\"uper\"");
    assert!(err.contains(&format!("--> arm.toml:{l}:{c}\n")), "{err}");
    assert_eq!((l, c), (8, 10));
    insta::assert_snapshot!(err);
}
