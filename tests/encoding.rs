//! A model file that is not UTF-8 (a Latin-1 `é` in a comment): the message gives the line
//! and column of the byte and says how to fix the file, from the library, the command line
//! and the macro's path alike (they share `compile_bytes`).

use kidym::compiler::compile_bytes;
use std::process::Command;

const LATIN1: &[u8] = b"[model]\nname = \"cart\"  # caf\xe9 au lait\ncoordinates = [\"x\"]\n";

#[test]
fn a_latin1_byte_is_located_with_a_true_help() {
    let Err(d) = compile_bytes("cafe.toml", LATIN1) else {
        panic!("a file that is not UTF-8 compiled");
    };
    let text = d.render();
    assert!(text.contains("cafe.toml:2:21"), "{text}");
    assert!(text.contains("byte 0xE9 at line 2, column 21"), "{text}");
    assert!(!text.contains("give the path"), "{text}");
    insta::assert_snapshot!("not_utf8", text);
}

#[test]
fn a_truncated_sequence_at_the_end_is_located_too() {
    // 0xC3 starts a two-byte sequence that the file ends before
    let Err(d) = compile_bytes("end.toml", b"[model]\n#\xc3") else {
        panic!("compiled");
    };
    let text = d.render();
    assert!(text.contains("byte 0xC3 at line 2, column 2"), "{text}");
}

#[test]
fn kidym_check_reports_the_byte() {
    let path = std::env::temp_dir().join(format!("kidym-latin1-{}.toml", std::process::id()));
    std::fs::write(&path, LATIN1).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    let _ = std::fs::remove_file(&path);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("byte 0xE9 at line 2, column 21"), "{err}");
}

#[test]
fn kidym_import_locates_a_latin1_byte_in_a_urdf() {
    let path = std::env::temp_dir().join(format!("kidym-latin1-{}.urdf", std::process::id()));
    std::fs::write(
        &path,
        b"<robot name=\"caf\xe9\">\n  <link name=\"a\"/>\n</robot>\n",
    )
    .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["import", path.to_str().unwrap()])
        .output()
        .unwrap();
    let _ = std::fs::remove_file(&path);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    // it said only "stream did not contain valid UTF-8", with no place
    assert!(
        err.contains("the URDF file is not UTF-8: byte 0xE9 at line 1, column 17")
            && err.contains(":1:17"),
        "{err}"
    );
}
