//! The CLI's CSV input and output are streams (issue 9 item 6): standard input (`-`,
//! `/dev/stdin`) and FIFOs work for every command that reads a CSV, a line-less input is a
//! clear error in bounded memory, and `kidym ik` answers each pose before the next is read.

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Output, Stdio};

const TWO_LINK: &str = "tests/data/two_link.toml";
const PUMA: &str = "models/puma560.toml";
const STATES: &str = "q1,q2,q1_v,q2_v,q1_a,q2_a\n0.1,0.2,0.3,0.4,0.5,0.6\n-1,2,0,0,1,-1\n";
const POSES: &str = "x,y,z,qw,qx,qy,qz\n0.5,0.1,0.3,0,1,0,0\n0.4,0.2,0.3,0,1,0,0\n";

/// `kidym args` with `input` on standard input.
fn with_stdin(args: &[&str], input: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("kidym runs");
    let mut stdin = child.stdin.take().expect("piped");
    stdin.write_all(input.as_bytes()).expect("kidym reads");
    drop(stdin);
    child.wait_with_output().expect("kidym ends")
}

/// A CSV in a temporary file.
fn file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("kidym-streams-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("writable");
    path
}

#[test]
fn every_csv_command_reads_standard_input() {
    let states = file("states.csv", STATES);
    let poses = file("poses.csv", POSES);
    let states = states.to_str().expect("UTF-8 path");
    let poses = poses.to_str().expect("UTF-8 path");
    let cases: [(Vec<&str>, &str, &str); 3] = [
        (vec!["fk", TWO_LINK, "--states"], states, STATES),
        (vec!["dynamics", TWO_LINK, "--states"], states, STATES),
        (vec!["ik", PUMA, "--poses"], poses, POSES),
    ];
    for (args, path, text) in cases {
        let from_file = with_stdin(&[args.as_slice(), &[path]].concat(), "");
        assert!(from_file.status.success(), "{args:?}: {from_file:?}");
        assert!(from_file.stdout.len() > 30, "{args:?}");
        for stdin in ["-", "/dev/stdin"] {
            let piped = with_stdin(&[args.as_slice(), &[stdin]].concat(), text);
            assert!(piped.status.success(), "{args:?} {stdin}: {piped:?}");
            assert_eq!(piped.stdout, from_file.stdout, "{args:?} {stdin}");
        }
    }
}

/// A FIFO can be opened once only: `ik` used to open `--poses` twice (header, then rows)
/// and blocked forever.
#[cfg(unix)]
#[test]
fn ik_reads_a_fifo() {
    let dir = std::env::temp_dir().join(format!("kidym-fifo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let fifo = dir.join("poses");
    let _ = std::fs::remove_file(&fifo);
    let made = Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    let child = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["ik", PUMA, "--poses"])
        .arg(&fifo)
        .stdout(Stdio::piped())
        .spawn()
        .expect("kidym runs");
    std::fs::write(&fifo, POSES).expect("the FIFO takes the poses");
    let o = child.wait_with_output().expect("kidym ends");
    assert!(o.status.success());
    // a header and two poses × eight configurations
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 17);
}

/// The first pose's eight rows arrive while the input is still open: the output is not
/// held until the end (a million poses took 1.8 GB).
#[test]
fn ik_answers_each_pose_before_reading_the_next() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["ik", PUMA, "--poses", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("kidym runs");
    let mut stdin = child.stdin.take().expect("piped");
    stdin
        .write_all(b"x,y,z,qw,qx,qy,qz\n0.5,0.1,0.3,0,1,0,0\n")
        .expect("kidym reads");
    stdin.flush().expect("flushed");
    let mut lines = BufReader::new(child.stdout.take().expect("piped")).lines();
    for _ in 0..9 {
        // blocks (and the test hangs) if the rows wait for the end of the input
        assert!(lines.next().is_some_and(|l| l.is_ok()));
    }
    drop(stdin);
    assert!(lines.next().is_none());
    assert!(child.wait().expect("kidym ends").success());
}

/// `kidym ARGS` (split into words by the shell) under a 1 GB address-space limit.
#[cfg(unix)]
fn kidym_in_1_gb(args: &str) -> std::process::Output {
    let script = format!("ulimit -v 1000000; exec \"$0\" {args}");
    Command::new("sh")
        .args(["-c", &script, env!("CARGO_BIN_EXE_kidym")])
        .output()
        .expect("sh runs")
}

/// `/dev/zero` has no line breaks: a clear error after at most a megabyte, not an attempt to
/// read it whole (it aborted allocating 2 GB). Run under a 1 GB address-space limit.
#[cfg(unix)]
#[test]
fn a_line_less_input_is_an_error_in_bounded_memory() {
    for (command, flag, model) in [
        ("fk", "--states", TWO_LINK),
        ("dynamics", "--states", TWO_LINK),
        ("ik", "--poses", PUMA),
    ] {
        let o = kidym_in_1_gb(&format!("{command} {model} {flag} /dev/zero"));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{command}: {err}");
        assert!(
            err.contains("/dev/zero") && err.contains("a line is longer than 1048576 bytes"),
            "{command}: {err}"
        );
    }
}

/// A model or URDF path to an endless file (`/dev/zero`): an error after 256 MiB, not a read
/// that took 24 GB before the system killed it (`kidym check`, `kidym import`). Run under a
/// 1 GB address-space limit.
#[cfg(unix)]
#[test]
fn an_endless_model_or_urdf_file_is_an_error_in_bounded_memory() {
    for (command, what) in [("check", "model file"), ("import", "URDF file")] {
        let o = kidym_in_1_gb(&format!("{command} /dev/zero"));
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{command}: {err}");
        assert!(
            err.contains(&format!("cannot read {what} `/dev/zero`"))
                && err.contains("more than 256 MiB"),
            "{command}: {err}"
        );
    }
}
