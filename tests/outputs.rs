//! An output path that names an input file is refused before anything is written:
//! `kidym import robot.urdf -o robot.urdf`, `kidym view arm.toml --html arm.toml`,
//! `kidym run … --html`, `kidym sweep … --csv` overwrote the file they had read.

use std::path::Path;
use std::process::Command;

fn kidym(args: &[&str], dir: &Path) -> (Option<i32>, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn an_output_that_is_the_input_is_refused_and_the_input_kept() {
    let dir = std::env::temp_dir().join(format!("kidym-outputs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = std::fs::read_to_string(root.join("models/welder.toml")).unwrap();
    let urdf = std::fs::read_to_string(root.join("tests/data/urdf/ur5_robot.urdf")).unwrap();
    std::fs::write(dir.join("arm.toml"), &model).unwrap();
    std::fs::write(dir.join("robot.urdf"), &urdf).unwrap();
    for (args, flag) in [
        (
            vec!["import", "robot.urdf", "-o", "./robot.urdf"],
            "--output",
        ),
        (vec!["view", "arm.toml", "--html", "arm.toml"], "--html"),
        (
            vec![
                "run",
                "arm.toml",
                "--motion",
                "spiral",
                "--html",
                "./arm.toml",
            ],
            "--html",
        ),
        (
            vec![
                "sweep", "arm.toml", "--motion", "spiral", "--base", "x=0", "--csv", "arm.toml",
            ],
            "--csv",
        ),
    ] {
        let (code, err) = kidym(&args, &dir);
        assert_eq!(code, Some(1), "{args:?}: {err}");
        assert!(
            err.contains(&format!("error: {flag} `"))
                && err.contains("is the input file")
                && err.contains("writing it would destroy it"),
            "{args:?}: {err}"
        );
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("arm.toml")).unwrap(),
        model
    );
    assert_eq!(
        std::fs::read_to_string(dir.join("robot.urdf")).unwrap(),
        urdf
    );
    // another path is written as before
    let (code, err) = kidym(&["view", "arm.toml", "--html", "page.html"], &dir);
    assert_eq!(code, Some(0), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
