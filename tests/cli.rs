//! The `kidym` command line: check, expand, fk and dynamics on real files.

mod common;

use common::{Rng, kidym, kidym_ok, random_state};
use std::process::{Command, Output};

kidym::model!("models/puma560.toml");

/// Runs `kidym COMMAND models/puma560.toml --states FILE` on a CSV file with `text`, asserts
/// that it failed with exit code 1 and returns its standard error.
fn states_error(command: &str, file: &str, text: &str) -> String {
    let path = temp_csv(file, text);
    let o = kidym(&[
        command,
        "models/puma560.toml",
        "--states",
        path.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stdout(&o));
    stderr(&o)
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_csv(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("kidym-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn check_summarises_the_model_with_operation_counts() {
    let out = kidym_ok(&["check", "models/puma560.toml"]);
    assert!(
        out.contains("coordinates  6 (q1, q2, q3, q4, q5, q6)"),
        "{out}"
    );
    assert!(out.contains("12 (6 drives, 6 rotors)"), "{out}");
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("rigid_body_dynamics"))
        .unwrap();
    assert!(
        line.contains("arithmetic") && line.contains("trig"),
        "{line}"
    );
}

#[test]
fn expand_prints_formatted_rust_with_the_models_names() {
    let code = kidym_ok(&["expand", "models/puma560.toml"]);
    syn::parse_file(&code).expect("the expansion is valid Rust");
    assert!(code.contains("pub mod puma560 {"));
    assert!(code.contains("pub fn inverse_dynamics<S: ::kidym::runtime::Scalar>("));
    assert!(
        code.contains("let ([s_q2, s_q3, s_q4, s_q5], [c_q2, c_q3, c_q4, c_q5]) = S::sin_cos_n(["),
        "the sines and cosines of the joint angles are named after them, in one batched call"
    );
    // One statement per line, as a formatter prints it.
    assert!(code.lines().all(|l| l.len() < 200 || l.contains("///")));
}

#[test]
fn dynamics_reads_columns_in_any_order_and_prints_exact_values() {
    let mut rng = Rng::new(5);
    let mut header: Vec<String> = vec!["comment".into()];
    for suffix in ["_a", "", "_v"] {
        for i in (1..=6).rev() {
            header.push(format!("q{i}{suffix}"));
        }
    }
    let mut text = header.join(",") + "\n";
    let mut states = Vec::new();
    for _ in 0..50 {
        let (_, q, qd, qdd) = random_state(&mut rng, 6);
        let mut row = vec!["x".to_string()];
        for v in [&qdd, &q, &qd] {
            for i in (0..6).rev() {
                row.push(format!("{:?}", v[i]));
            }
        }
        text += &(row.join(",") + "\n");
        states.push((q, qd, qdd));
    }
    let path = temp_csv("states.csv", &text);
    let out = kidym_ok(&[
        "dynamics",
        "models/puma560.toml",
        "--states",
        path.to_str().unwrap(),
    ]);
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("M1,M2,M3,M4,M5,M6"));
    for (line, (q, qd, qdd)) in lines.zip(&states) {
        let want = puma560::inverse_dynamics(
            0.0,
            &q[..].try_into().unwrap(),
            &qd[..].try_into().unwrap(),
            &qdd[..].try_into().unwrap(),
        );
        let got: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        for (g, w) in got.iter().zip(&want) {
            assert_eq!(
                g.to_bits(),
                w.to_bits(),
                "printed values read back to the same bits"
            );
        }
    }
}

#[test]
fn missing_columns_are_named() {
    let err = states_error(
        "dynamics",
        "partial.csv",
        "q1,q2,q3,q4,q5,q6,q1_v\n0,0,0,0,0,0,0\n",
    );
    assert!(
        err.contains("`q2_v`") && err.contains("`q6_a`") && !err.contains("`q1_v`"),
        "{err}"
    );
}

#[test]
fn a_column_named_twice_is_rejected() {
    let err = states_error("fk", "twice.csv", "q1,q2,q3,q4,q5,q3,q6\n0,0,0,0,0,1,0\n");
    assert!(
        err.contains("`q3` appears twice") && err.contains("columns 3 and 6"),
        "{err}"
    );
    // A column the command does not read may repeat.
    let path = temp_csv(
        "extra_twice.csv",
        "q1,q2,q3,q4,q5,q6,x,x\n0,0,0,0,0,0,1,2\n",
    );
    kidym_ok(&[
        "fk",
        "models/puma560.toml",
        "--states",
        path.to_str().unwrap(),
    ]);
}

#[test]
fn bad_numbers_name_line_and_column() {
    let err = states_error(
        "fk",
        "bad.csv",
        "q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0\n0,0,zero,0,0,0\n",
    );
    assert!(
        err.contains("line 3") && err.contains("`q3`") && err.contains("`zero`"),
        "{err}"
    );
}

#[test]
fn fk_prints_the_pose_of_the_chosen_body() {
    let path = temp_csv("fk.csv", "q6,q5,q4,q3,q2,q1\n0.1,0.2,0.3,0.4,0.5,0.6\n");
    let q = [0.6, 0.5, 0.4, 0.3, 0.2, 0.1];
    for (body, index) in [(None, 5), (Some("link3"), 2)] {
        let mut args = vec![
            "fk",
            "models/puma560.toml",
            "--states",
            path.to_str().unwrap(),
        ];
        if let Some(b) = body {
            args.extend(["--body", b]);
        }
        let out = kidym_ok(&args);
        let mut lines = out.lines();
        assert_eq!(lines.next(), Some("x,y,z,qw,qx,qy,qz"));
        let got: Vec<f64> = lines
            .next()
            .unwrap()
            .split(',')
            .map(|c| c.parse().unwrap())
            .collect();
        let want = puma560::body_poses(&q)[index].to_array();
        assert_eq!(got, want.map(|v| v + 0.0).to_vec());
    }
    let o = kidym(&[
        "fk",
        "models/puma560.toml",
        "--states",
        path.to_str().unwrap(),
        "--body",
        "link9",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no body `link9`"));
}

#[test]
fn an_unreadable_model_is_reported() {
    let o = kidym(&["check", "models/nonexistent.toml"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("cannot read model file `models/nonexistent.toml`"));
}

kidym::model!("models/welder.toml");

#[test]
fn ik_writes_every_configuration_of_every_pose() {
    let qs = [
        [0.3, -0.4, 0.8, 0.2, 0.9, -0.3],
        [1.2, -0.8, 0.4, -0.6, -0.7, 1.1],
    ];
    let mut text = String::from("x,y,z,qw,qx,qy,qz,extra\n");
    for q in &qs {
        let p = puma560::forward_kinematics(q).to_array();
        text += &format!("{},1\n", p.map(|v| format!("{v:?}")).join(","));
    }
    text += "9,9,9,1,0,0,0,1\n";
    text += "0.5,0.1,0.3,1,1,0,0,1\n";
    let path = temp_csv("poses.csv", &text);
    let out = kidym_ok(&[
        "ik",
        "models/puma560.toml",
        "--poses",
        path.to_str().unwrap(),
    ]);
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("pose,config,q1,q2,q3,q4,q5,q6,status"));
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 4 * 8);
    let mut outside_rows = 0;
    for row in &rows[..16] {
        let cells: Vec<&str> = row.split(',').collect();
        let q: [f64; 6] = std::array::from_fn(|i| cells[2 + i].parse().unwrap());
        // a solution outside a joint range (q3 = 0.8 > π/4 in the first pose) says so
        let outside = q
            .iter()
            .zip(&puma560::RANGES)
            .position(|(&v, r)| r.is_some_and(|(lo, hi)| v < lo || v > hi));
        match outside {
            None => assert_eq!(cells[8], "ok", "{row}"),
            Some(i) => {
                assert!(
                    cells[8].starts_with(&format!("ok; but q{} = ", i + 1))
                        && cells[8].contains("is outside its range"),
                    "{row}"
                );
                outside_rows += 1;
            }
        }
        let pose_index: usize = cells[0].parse().unwrap();
        let want = puma560::forward_kinematics(&qs[pose_index]);
        let got = puma560::forward_kinematics(&q);
        for i in 0..3 {
            assert!((want.position[i] - got.position[i]).abs() < 1e-10);
        }
    }
    assert!(outside_rows > 0, "q3 = 0.8 lies outside q3's range");
    for row in &rows[24..] {
        assert!(
            row.contains("not a unit quaternion (norm 1.414214e0)"),
            "{row}"
        );
    }
    for row in &rows[16..24] {
        assert!(row.contains("out of reach"), "{row}");
        assert!(
            row.contains(",,,,,,"),
            "no numbers for an unreachable pose: {row}"
        );
    }
}

#[test]
fn ik_takes_the_three_tool_points() {
    let q = [0.3, -0.4, 0.8, 0.2, 0.9, -0.3];
    let [k, e, d] = welder::points(&q);
    let text = format!(
        "D_x,D_y,D_z,E_x,E_y,E_z,K_x,K_y,K_z\n{}\n",
        [d, e, k]
            .iter()
            .flatten()
            .map(|v| format!("{v:?}"))
            .collect::<Vec<_>>()
            .join(",")
    );
    let path = temp_csv("points.csv", &text);
    let out = kidym_ok(&[
        "ik",
        "models/welder.toml",
        "--poses",
        path.to_str().unwrap(),
    ]);
    let upper = out
        .lines()
        .find(|l| l.starts_with("0,upper,"))
        .expect("the paper's upper configuration");
    assert!(upper.ends_with(",ok"), "{upper}");
    let bad = temp_csv("nothing.csv", "a,b\n1,2\n");
    let o = kidym(&["ik", "models/welder.toml", "--poses", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("x,y,z,qw,qx,qy,qz") && err.contains("K_x,K_y,K_z,E_x"),
        "{err}"
    );
    // points with one column missing: that column is named
    let partial = temp_csv(
        "partial_points.csv",
        "K_x,K_y,K_z,E_x,E_y,E_z,D_x,D_y\n0,0,0,0,0,0,0,0\n",
    );
    let o = kidym(&[
        "ik",
        "models/welder.toml",
        "--poses",
        partial.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("lacks the column `D_z`") && !err.contains("`qw`"),
        "{err}"
    );
}

#[path = "../examples/welder_spiral.rs"]
#[allow(dead_code)]
mod welder_spiral;

#[test]
fn run_prints_the_same_table_as_the_generated_code() {
    let cli = kidym_ok(&["run", "models/welder.toml", "--motion", "spiral"]);
    assert_eq!(
        cli,
        welder_spiral::table(),
        "the CLI (interpreter) and the example (macro) print the same table"
    );
    assert!(
        cli.contains("work, J") && cli.contains("Selected:"),
        "{cli}"
    );
}

#[test]
fn run_writes_json_and_csv_and_rejects_bad_requests() {
    let dir = std::env::temp_dir().join(format!("kidym-run-{}", std::process::id()));
    let out = kidym_ok(&[
        "run",
        "models/welder.toml",
        "--motion",
        "spiral",
        "--samples",
        "201",
        "--json",
        "--csv",
        dir.to_str().unwrap(),
        "--configurations",
        "upper,lower",
    ]);
    let doc: serde_json::Value = serde_json::from_str(&out).expect("valid JSON");
    let configs = doc["configurations"].as_array().unwrap();
    assert_eq!(configs.len(), 2);
    for c in configs {
        for key in [
            "name",
            "feasible",
            "reason",
            "work",
            "total_work",
            "energy_drawn",
            "energy_absolute",
            "peak_drive",
            "peak_rate",
            "kinetic_start",
            "kinetic_end",
            "potential_start",
            "potential_end",
            "dissipated",
        ] {
            assert!(c.get(key).is_some(), "{key} missing in {c}");
        }
    }
    assert!(doc.get("criterion").is_some() && doc.get("selected").is_some());
    let upper = std::fs::read_to_string(dir.join("upper.csv")).unwrap();
    assert!(upper.starts_with("t,q1,"), "{}", &upper[..60]);
    assert_eq!(upper.lines().count(), 202);
    // an infeasible configuration's laws up to the sample before it failed
    let dir2 = std::env::temp_dir().join(format!("kidym-cli-csv2-{}", std::process::id()));
    kidym_ok(&[
        "run",
        "models/welder.toml",
        "--motion",
        "spiral",
        "--samples",
        "201",
        "--csv",
        dir2.to_str().unwrap(),
        "--configurations",
        "upper,back_upper",
    ]);
    let back = std::fs::read_to_string(dir2.join("back_upper.csv")).unwrap();
    let rows = back.lines().count() - 1;
    assert!(
        rows > 150 && rows < 201,
        "{rows} samples before t = 3.744 s"
    );
    // An even number of samples is made odd, and the user is told.
    let o = kidym(&[
        "run",
        "models/welder.toml",
        "--motion",
        "spiral",
        "--samples",
        "200",
        "--configurations",
        "lower",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("using 201 instead of 200") && stdout(&o).contains("201 samples"),
        "{}",
        stderr(&o)
    );
    // unknown motion, configuration, criterion; a near miss gets a suggestion
    for (args, want) in [
        (vec!["--motion", "zigzag"], "has no motion `zigzag`"),
        (vec!["--motion", "spiarl"], "did you mean `spiral`?"),
        (
            vec!["--motion", "spiral", "--configurations", "upper,"],
            "an empty name (a comma too many?)",
        ),
        (
            vec!["--motion", "spiral", "--configurations", "uper"],
            "did you mean `upper`?",
        ),
        (
            vec!["--motion", "spiral", "--criterion", "peak-drives"],
            "did you mean `peak-drive`?",
        ),
        (
            vec!["--motion", "spiral", "--configurations", "sideways"],
            "has no configuration `sideways`",
        ),
        (
            vec!["--motion", "spiral", "--criterion", "cheapest"],
            "unknown criterion",
        ),
        (
            vec![
                "--motion",
                "spiral",
                "--configurations",
                "upper,lower,upper",
            ],
            "`upper` is named twice",
        ),
        (
            vec!["--motion", "spiral", "--samples", "18446744073709551615"],
            "help: give --samples 10000001 or fewer",
        ),
        (
            vec![
                "--motion",
                "spiral",
                "--samples",
                "2000001",
                "--csv",
                "/nonexistent",
            ],
            "with --csv (which keeps every sample in memory)",
        ),
    ] {
        let mut a = vec!["run", "models/welder.toml"];
        a.extend(args);
        let o = kidym(&a);
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr(&o).contains(want), "{}", stderr(&o));
    }
}

#[test]
fn run_exits_non_zero_when_no_configuration_is_feasible() {
    // the spiral moved 1 m away: out of reach for every configuration
    let text = std::fs::read_to_string("models/welder.toml")
        .unwrap()
        .replace("xD = 0.6 ", "xD = 1.6 ");
    assert!(text.contains("xD = 1.6"));
    let path = temp_csv("far_welder.toml", &text);
    let o = kidym(&["run", path.to_str().unwrap(), "--motion", "spiral"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("no configuration can carry out motion `spiral`"),
        "{err}"
    );
    assert!(stdout(&o).contains("out of reach"), "{}", stdout(&o));
}

#[test]
fn a_closed_output_ends_the_run_quietly() {
    // `kidym … | head -1`: the reader goes away; no panic, no message
    use std::io::Read as _;
    let mut child = Command::new(env!("CARGO_BIN_EXE_kidym"))
        .args(["expand", "models/welder.toml"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the kidym binary runs");
    drop(child.stdout.take());
    let status = child.wait().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    assert!(status.success(), "{status}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    // a full disk is an error that says so
    if let Ok(full) = std::fs::File::create("/dev/full") {
        let o = Command::new(env!("CARGO_BIN_EXE_kidym"))
            .args(["check", "models/welder.toml"])
            .stdout(full)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(
            stderr(&o).contains("error: cannot write the output"),
            "{}",
            stderr(&o)
        );
    }
}

#[test]
fn dynamics_outputs_mass_matrix_and_forward_dynamics() {
    let mut rng = Rng::new(11);
    let q_names: Vec<String> = (1..=6).map(|i| format!("q{i}")).collect();
    let v_names: Vec<String> = (1..=6).map(|i| format!("q{i}_v")).collect();
    let drives: Vec<String> = (1..=6).map(|i| format!("M{i}")).collect();
    let mut text = [q_names.clone(), v_names, drives].concat().join(",") + "\n";
    let mut states = Vec::new();
    for _ in 0..20 {
        let (_, q, qd, _) = random_state(&mut rng, 6);
        let tau: Vec<f64> = (0..6).map(|_| rng.range(-20.0, 20.0)).collect();
        let cells: Vec<String> = [&q, &qd, &tau]
            .iter()
            .flat_map(|v| v.iter().map(|x| format!("{x:?}")))
            .collect();
        text += &(cells.join(",") + "\n");
        states.push((q, qd, tau));
    }
    let path = temp_csv("forward.csv", &text);
    let p = path.to_str().unwrap();
    let mass = kidym_ok(&[
        "dynamics",
        "models/puma560.toml",
        "--states",
        p,
        "--output",
        "mass-matrix",
    ]);
    let mut lines = mass.lines();
    assert!(lines.next().unwrap().starts_with("M_q1_q1,M_q1_q2,"));
    for (line, (q, _, _)) in lines.zip(&states) {
        let want = puma560::mass_matrix(&q[..].try_into().unwrap());
        let got: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let want: Vec<f64> = want.iter().flatten().copied().collect();
        assert_eq!(got, want);
    }
    let fwd = kidym_ok(&[
        "dynamics",
        "models/puma560.toml",
        "--states",
        p,
        "--output",
        "forward",
    ]);
    let mut lines = fwd.lines();
    assert_eq!(lines.next(), Some("q1_a,q2_a,q3_a,q4_a,q5_a,q6_a"));
    for (line, (q, qd, tau)) in lines.zip(&states) {
        let qdd: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let back = puma560::inverse_dynamics(
            0.0,
            &q[..].try_into().unwrap(),
            &qd[..].try_into().unwrap(),
            &qdd[..].try_into().unwrap(),
        );
        assert!(common::rel_err(&back, tau) < 1e-12, "{back:?} {tau:?}");
    }
    // the drive columns are what forward dynamics needs besides the state
    let path = temp_csv(
        "no_drives.csv",
        "q1,q2,q3,q4,q5,q6,q1_v,q2_v,q3_v,q4_v,q5_v,q6_v\n0,0,0,0,0,0,0,0,0,0,0,0\n",
    );
    let o = kidym(&[
        "dynamics",
        "models/puma560.toml",
        "--states",
        path.to_str().unwrap(),
        "--output",
        "forward",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("`M1`") && err.contains("one column per drive"),
        "{err}"
    );
}
