//! Bad URDFs (`tests/malformed_urdf/*.urdf`): each is refused — never a panic — with a
//! message naming the file, line and column, quoting the line with a caret and saying what
//! would be right; the messages are insta snapshots (`tests/urdf/snapshots/`).

use kidym::compiler::urdf::{self, Options};
use std::path::Path;

/// How many bad URDFs the corpus holds (docs/urdf.md gives the figure).
const CORPUS: usize = 31;

#[test]
fn every_bad_urdf_gets_a_located_message() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/malformed_urdf");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "urdf"))
        .collect();
    files.sort();
    assert_eq!(files.len(), CORPUS, "update CORPUS and docs/urdf.md");
    for path in files {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&path).unwrap();
        let shown = format!("tests/malformed_urdf/{name}");
        let d = match urdf::import(&shown, &text, &Options::default()) {
            Ok(m) => panic!("{shown} was imported, but it is bad:\n{}", m.text),
            Err(d) => d,
        };
        let rendered = d.render();
        assert!(
            d.list.iter().all(|p| p.span.is_some() && p.help.is_some()),
            "{shown}: every problem is located and has a help\n{rendered}"
        );
        assert!(
            rendered.contains(&format!("{shown}:")),
            "{shown}: no file:line:column\n{rendered}"
        );
        insta::assert_snapshot!(name.trim_end_matches(".urdf").to_string(), rendered);
    }
}

#[test]
fn a_tool_that_is_no_link_or_has_children_is_refused() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/urdf/ur5_robot.urdf"),
    )
    .unwrap();
    for (tool, says) in [
        ("tool1", "did you mean `tool0`?"),
        ("wrist_3_link", "has child links"),
    ] {
        let opts = Options {
            tool: Some(tool.into()),
        };
        let d = urdf::import("ur5_robot.urdf", &text, &opts)
            .unwrap_err()
            .render();
        assert!(d.contains(says), "{d}");
    }
}

#[test]
fn a_huge_axis_is_normalised_not_zeroed() {
    // the squares of 1e308 overflow: the axis became `ra(0, 0, 0, j1)`, a model that fails
    let text = r#"<robot name="r"><link name="base"/><link name="arm"/>
<joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="1e308 1e308 0"/></joint>
</robot>"#;
    let m = urdf::import("huge_axis.urdf", text, &Options::default()).expect("imported");
    assert!(
        m.text
            .contains("ra(0.7071067811865475, 0.7071067811865475, 0, j1)"),
        "{}",
        m.text
    );
    kidym::compiler::compile("huge_axis.toml", &m.text).expect("the imported model compiles");
}

/// A URDF whose numbers make constants beyond f64 (a joint 1e200 m from the axis before it: m·r² overflows): the
/// importer maps it, `kidym check` would refuse the model, so `kidym import` refuses it with
/// check's message located in the URDF instead of writing that model. (A number of an
/// `<inertial>` is refused too, but named only by file: check maps frames, not inertias,
/// back into the URDF.)
#[test]
fn kidym_import_refuses_what_check_would_refuse_located_in_the_urdf() {
    let dir = std::env::temp_dir().join(format!("kidym-import-refused-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("heavy.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="r"><link name="base"/>
<link name="arm"/><link name="fore"><inertial><mass value="1"/>
<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
<joint name="j2" type="revolute"><parent link="arm"/><child link="fore"/>
<origin xyz="1e200 0 0"/><axis xyz="0 0 1"/></joint>
</robot>"#,
    )
    .unwrap();
    let out = dir.join("heavy.toml");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args([
            "import",
            urdf.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("not finite") && err.contains("heavy.urdf:5:14"),
        "{err}"
    );
    assert!(!out.exists(), "no model written");
    let _ = std::fs::remove_dir_all(&dir);
}
