//! `kidym run --csv DIR`: a directory that cannot take the files fails before the
//! computation, naming the file; the files are written all or nothing (temporary names,
//! then renames), so no partial or temporary file is left behind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn run_csv(dir: &Path, configurations: Option<&str>) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_kidym"));
    c.args([
        "run",
        "models/welder.toml",
        "--motion",
        "spiral",
        "--samples",
        "51",
    ])
    .arg("--csv")
    .arg(dir);
    if let Some(names) = configurations {
        c.args(["--configurations", names]);
    }
    c.output().unwrap()
}

fn fresh(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kidym-csv-dir-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&dir);
    dir
}

fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_file_in_place_of_the_directory_fails_before_computing() {
    let path = fresh("file");
    std::fs::write(&path, "not a directory").unwrap();
    let o = run_csv(&path, None);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("is a file, not a directory"), "{err}");
    assert!(err.contains(path.to_str().unwrap()), "{err}");
    // nothing was computed: no table
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    let _ = std::fs::remove_file(&path);
}

#[test]
fn a_directory_in_place_of_a_file_is_named_before_computing() {
    let dir = fresh("blocked");
    std::fs::create_dir_all(dir.join("lower.csv")).unwrap();
    let o = run_csv(&dir, None);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("lower.csv` is a directory"), "{err}");
    assert!(err.contains("configuration `lower`"), "{err}");
    assert!(o.stdout.is_empty());
    // no file written, no temporary left
    assert_eq!(listing(&dir), ["lower.csv"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn files_are_replaced_whole_and_no_temporary_is_left() {
    let dir = fresh("ok");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("upper.csv"), "stale").unwrap();
    let o = run_csv(&dir, Some("upper,lower"));
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(listing(&dir), ["lower.csv", "upper.csv"]);
    let text = std::fs::read_to_string(dir.join("upper.csv")).unwrap();
    assert!(text.starts_with("t,q1,"), "{text}");
    // header and 51 samples (fewer do not resolve the spiral's power to the balance
    // tolerance, 1e-6: docs/run.md)
    assert_eq!(text.lines().count(), 52);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_directory_that_cannot_be_written_fails_before_computing() {
    // read-only only binds without root's override (CI runs as root): skip if it does not
    let dir = fresh("readonly");
    std::fs::create_dir_all(&dir).unwrap();
    let mut perm = std::fs::metadata(&dir).unwrap().permissions();
    perm.set_readonly(true);
    std::fs::set_permissions(&dir, perm.clone()).unwrap();
    let binds = std::fs::write(dir.join("probe"), "").is_err();
    if binds {
        let o = run_csv(&dir, None);
        assert_eq!(o.status.code(), Some(1));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("cannot write into"), "{err}");
        assert!(o.stdout.is_empty());
    }
    #[allow(clippy::permissions_set_readonly_false)]
    perm.set_readonly(false);
    std::fs::set_permissions(&dir, perm).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
}
