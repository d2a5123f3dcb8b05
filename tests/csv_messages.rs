//! Messages about CSV inputs: the physical line (as an editor shows it) after blank lines
//! and multi-line fields, control characters made visible, a hint when a header differs
//! from the coordinates only by case. Snapshots with the temporary path replaced.

use std::process::Command;

/// Runs `kidym COMMAND models/puma560.toml --states FILE` on `text`; it must fail. Returns
/// standard error with the file's path written `states.csv`.
fn states_error(command: &str, name: &str, text: &[u8]) -> String {
    let dir = std::env::temp_dir().join(format!("kidym-csv-messages-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args([command, "models/puma560.toml", "--states"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    String::from_utf8_lossy(&o.stderr).replace(path.to_str().unwrap(), "states.csv")
}

#[test]
fn a_bad_cell_after_blank_lines_names_its_physical_line() {
    // header on line 1, blank lines 2 and 4, the bad row on line 6 (record 3)
    let text = b"q1,q2,q3,q4,q5,q6\n\n0,0,0,0,0,0\n\n\n0,0,zero,0,0,0\n";
    let err = states_error("fk", "blank.csv", text);
    assert!(err.contains("line 6, column `q3`"), "{err}");
    insta::assert_snapshot!("csv_bad_cell_after_blank_lines", err);
    // the same with Windows line ends
    let crlf = String::from_utf8_lossy(text).replace('\n', "\r\n");
    let err = states_error("fk", "blank_crlf.csv", crlf.as_bytes());
    assert!(err.contains("line 6, column `q3`"), "{err}");
}

#[test]
fn a_bad_cell_after_a_multi_line_field_names_its_physical_line() {
    // the extra column's quoted field spans lines 2 to 4; the bad row is on line 5
    let text = b"q1,q2,q3,q4,q5,q6,note\n0,0,0,0,0,0,\"one\ntwo\nthree\"\n0,0,0,0,x,0,\n";
    let err = states_error("fk", "multi.csv", text);
    assert!(err.contains("line 5, column `q5`"), "{err}");
}

#[test]
fn a_row_of_the_wrong_length_names_its_physical_line() {
    let text = b"q1,q2,q3,q4,q5,q6\n\n0,0,0,0,0,0\n0,0,0\n";
    let err = states_error("fk", "short.csv", text);
    assert!(err.contains("line 4"), "{err}");
    insta::assert_snapshot!("csv_row_of_wrong_length", err);
}

#[test]
fn a_nul_byte_is_visible() {
    let text = b"q1,q2,q3,q4,q5,q6\n0,0,0\x00,0,0,0\n";
    let err = states_error("fk", "nul.csv", text);
    assert!(err.contains(r"`0\u{0}` is not a finite number"), "{err}");
    assert!(!err.contains('\0'), "{err}");
    insta::assert_snapshot!("csv_nul_byte", err);
}

#[test]
fn a_header_in_upper_case_gets_a_case_hint() {
    let text = b"Q1,Q2,Q3,Q4,Q5,Q6\n0,0,0,0,0,0\n";
    let err = states_error("fk", "upper.csv", text);
    assert!(
        err.contains("column names are case-sensitive: `Q1` is not `q1`"),
        "{err}"
    );
    insta::assert_snapshot!("csv_header_upper_case", err);
}

#[test]
fn dynamics_names_the_physical_line_too() {
    let text = b"q1,q2,q3,q4,q5,q6,q1_v,q2_v,q3_v,q4_v,q5_v,q6_v,q1_a,q2_a,q3_a,q4_a,q5_a,q6_a\n\n\n0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,inf\n";
    let err = states_error("dynamics", "dyn.csv", text);
    assert!(err.contains("line 4, column `q6_a`"), "{err}");
}

#[test]
fn an_empty_file_says_it_is_empty_and_which_header_it_needs() {
    // it said "lacks the columns … its header is: " with nothing after the colon
    let err = states_error("fk", "empty.csv", b"");
    assert!(
        err.contains("`states.csv` is empty: the first line must be a header naming the columns (q1,q2,q3,q4,q5,q6)"),
        "{err}"
    );
    insta::assert_snapshot!("csv_empty_file", err);
    // blank lines only are empty too; a first line of empty names is not
    let err = states_error("fk", "blank.csv", b"\n\n\n");
    assert!(err.contains("`states.csv` is empty"), "{err}");
    let err = states_error("fk", "commas.csv", b",,,\n1,2,3\n");
    assert!(
        err.contains("`states.csv` line 1: the header names no column"),
        "{err}"
    );
}

#[test]
fn a_cell_that_is_not_utf8_names_line_and_column() {
    // it gave the csv crate's "record 1 (line 2, field: 2, byte: 18): invalid utf-8: …",
    // counting fields from 0 and naming no column
    let err = states_error("fk", "latin1.csv", b"q1,q2,q3,q4,q5,q6\n\n0,0,\xe9,0,0,0\n");
    assert!(
        err.contains("`states.csv` line 3, column `q3` (field 3): the cell is not valid UTF-8"),
        "{err}"
    );
    assert!(err.contains("iconv -f latin1"), "{err}");
    insta::assert_snapshot!("csv_cell_not_utf8", err);
    // a UTF-16 file fails in its header
    let err = states_error("fk", "utf16.csv", b"\xff\xfeq\x001\x00\n\x00");
    assert!(
        err.contains("line 1 (field 1 of the header): the header is not valid UTF-8"),
        "{err}"
    );
}

#[test]
fn an_unclosed_quote_is_suspected() {
    let err = states_error(
        "fk",
        "quote.csv",
        b"q1,q2,q3,q4,q5,q6\n0,0,\"0,0,0,0\n0,0,0,0,0,0\n",
    );
    // the quote opened on line 2 takes the rest of the file: the reader fails at its end
    assert!(err.contains("line 3: the row has 3 fields"), "{err}");
    assert!(
        err.contains("field 3 runs over several lines, up to this one: is a closing `\"` missing?"),
        "{err}"
    );
}

#[test]
fn invisible_characters_are_shown_escaped() {
    // a byte-order mark at the start of a row showed as `﻿0` (looks like `0`)
    let err = states_error(
        "fk",
        "bom.csv",
        "q1,q2,q3,q4,q5,q6\n\u{feff}0,0,0,0,0,0\n".as_bytes(),
    );
    assert!(err.contains(r"`\u{feff}0` is not a finite number"), "{err}");
    // a zero-width space in a header name
    let err = states_error(
        "fk",
        "zw.csv",
        "q1\u{200b},q2,q3,q4,q5,q6\n0,0,0,0,0,0\n".as_bytes(),
    );
    assert!(err.contains(r"its header is: q1\u{200b},q2"), "{err}");
}

#[test]
fn a_result_that_overflows_names_the_file_and_the_columns() {
    // it said "the state on line 2 gives a non-finite result: [NaN, NaN, …]", no file
    let text = b"q1,q2,q3,q4,q5,q6,q1_v,q2_v,q3_v,q4_v,q5_v,q6_v,q1_a,q2_a,q3_a,q4_a,q5_a,q6_a\n0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n0,0,0,0,0,0,1e308,1e308,0,0,0,0,0,0,0,0,0,0\n";
    let err = states_error("dynamics", "overflow.csv", text);
    assert!(
        err.contains(
            "`states.csv` line 3: the state gives a result that is not finite: `M1` = NaN"
        ),
        "{err}"
    );
    insta::assert_snapshot!("csv_result_not_finite", err);
}

/// `kidym ik` on `text` (exit 0: bad poses are rows with a status); returns standard
/// output and standard error.
fn ik_run(model: &str, name: &str, text: &[u8]) -> (String, String) {
    let dir = std::env::temp_dir().join(format!("kidym-csv-messages-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["ik", model, "--poses"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let shown = |b: &[u8]| String::from_utf8_lossy(b).replace(path.to_str().unwrap(), "poses.csv");
    (shown(&o.stdout), shown(&o.stderr))
}

#[test]
fn ik_says_where_a_pose_that_is_not_unit_or_not_rigid_is() {
    // the rows' `pose` column counts poses, not lines: standard error names the line
    let text = b"x,y,z,qw,qx,qy,qz\n0.5,0,0.6,1,0,0,0\n\n0.5,0,0.6,1,1,0,0\n0.5,0,0.6,0,0,0,0\n0.5,0,0.6,1e200,1e200,0,0\n";
    let (out, err) = ik_run("models/puma560.toml", "not_unit.csv", text);
    assert!(
        out.contains("1,lun,,,,,,,the orientation is not a unit quaternion"),
        "{out}"
    );
    for (line, pose, norm) in [
        (4, 1, "1.414214e0"),
        (5, 2, "0.000000e0"),
        (6, 3, "1.414214e200"),
    ] {
        let want = format!(
            "warning: `poses.csv` line {line}, columns `qw`,`qx`,`qy`,`qz`: the orientation is not a unit quaternion (norm {norm}); normalise it (pose {pose}: no configuration is solved)"
        );
        assert!(err.contains(&want), "{want}\n{err}");
    }
    assert_eq!(err.lines().count(), 3, "{err}");
    // three tool points on one line
    let text = b"K_x,K_y,K_z,E_x,E_y,E_z,D_x,D_y,D_z\n0,0,0,1,1,1,2,2,2\n";
    let (_, err) = ik_run("models/welder.toml", "collinear.csv", text);
    assert!(
        err.contains("warning: `poses.csv` line 2, columns `K_x`,`K_y`,`K_z`,`E_x`"),
        "{err}"
    );
}

#[test]
fn a_huge_cell_is_cut_in_the_message() {
    // 500 000 digits parse as infinity: the message quoted them all (500 KB of stderr)
    let text = format!("q1,q2,q3,q4,q5,q6\n0,0,0,0,0,1{}\n", "0".repeat(500_000));
    let err = states_error("fk", "long.csv", text.as_bytes());
    assert!(err.contains("line 2, column `q6`"), "{err}");
    assert!(
        err.contains("… (500001 characters)` is not a finite number"),
        "{err}"
    );
    assert!(err.len() < 500, "{} bytes", err.len());
}

#[test]
fn a_missing_time_column_is_explained() {
    // tests/data/long_chain.toml's given force depends on t
    let dir = std::env::temp_dir().join(format!("kidym-csv-messages-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("no_t.csv");
    std::fs::write(&path, "q1,q2,q1_v,q2_v,q1_a,q2_a\n0,0,0,0,0,0\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["dynamics", "tests/data/long_chain.toml", "--states"])
        .arg(&path)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("lacks the column `t`"), "{err}");
    assert!(
        err.contains("and `t`, the time in s, which the model's given forces depend on"),
        "{err}"
    );
}
