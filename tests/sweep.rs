//! The placement sweep: every cell is the comparison at that placement, bit for bit (in
//! parallel, generated code and the CLI's interpreter alike, and `kidym run --base`), the
//! best cell and the feasible region follow from the cells, and a stopped sweep keeps the
//! cells it finished.

mod common;

use kidym::compare::sweep::{Grid, Placed, Placement, sweep, sweep_model};
use kidym::compare::{Options, compare};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

kidym::model!("models/welder.toml");

fn options() -> Options {
    Options {
        samples: 101,
        ..Options::default()
    }
}

const GRID: &str = "x=-0.2:0.2:3,y=-0.2:0.2:2,z=-0.1:0.1:2,yaw=-0.5:0.5:2";

#[test]
fn every_cell_is_the_comparison_at_its_placement_bit_for_bit() {
    let spiral = welder::motion("spiral").expect("the spiral");
    let grid = Grid::parse(GRID).unwrap();
    let seen = Mutex::new(Vec::new());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let s = pool.install(|| {
        sweep_model(
            &welder::Model,
            &spiral,
            &grid,
            &options(),
            |c| seen.lock().unwrap().push(c.index),
            &AtomicBool::new(false),
        )
    });
    assert!(!s.interrupted);
    assert_eq!(s.cells.len(), 24);
    let mut seen = seen.into_inner().unwrap();
    seen.sort_unstable();
    assert_eq!(
        seen,
        (0..24).collect::<Vec<_>>(),
        "every cell reported once"
    );
    for (k, cell) in s.cells.iter().enumerate() {
        assert_eq!(cell.index, k);
        assert_eq!(cell.placement, grid.placement(k));
        let alone = compare(
            &welder::Model,
            &Placed::new(&spiral, cell.placement),
            &options(),
        );
        // Debug prints every f64 exactly (and −0 apart from 0)
        assert_eq!(
            format!("{:?}", cell.comparison),
            format!("{alone:?}"),
            "cell {k}"
        );
    }
    // the sweep's summary follows from its cells
    let region = s
        .region()
        .expect("the spiral is feasible near the model's own base");
    let feasible: Vec<_> = s.cells.iter().filter(|c| c.feasible() > 0).collect();
    assert_eq!(region.cells, feasible.len());
    assert!(feasible.len() < 24, "some placements are out of reach");
    for c in &feasible {
        assert!(region.x.0 <= c.placement.x && c.placement.x <= region.x.1);
    }
    let (best, config, value) = s.best().unwrap();
    for c in &s.cells {
        if let Some((_, v)) = c.best() {
            assert!(value <= v);
        }
    }
    assert_eq!(best.best(), Some((config, value)));
}

#[test]
fn the_zero_placement_is_the_plain_comparison() {
    let spiral = welder::motion("spiral").expect("the spiral");
    let placed = compare(
        &welder::Model,
        &Placed::new(&spiral, Placement::default()),
        &options(),
    );
    let plain = compare(&welder::Model, &spiral, &options());
    assert_eq!(placed, plain);
}

#[test]
fn a_stopped_sweep_keeps_the_cells_it_finished() {
    let spiral = welder::motion("spiral").expect("the spiral");
    let grid = Grid::parse("x=-0.2:0.2:40").unwrap();
    let stop = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let s = sweep(
        &grid,
        || (),
        |(), p| compare(&welder::Model, &Placed::new(&spiral, *p), &options()),
        |_| {
            if done.fetch_add(1, Ordering::SeqCst) + 1 == 3 {
                stop.store(true, Ordering::SeqCst);
            }
        },
        &stop,
    );
    assert!(s.interrupted);
    assert_eq!(s.cells.len(), done.load(Ordering::SeqCst));
    assert!(
        s.cells.len() >= 3 && s.cells.len() < 40,
        "{}",
        s.cells.len()
    );
    assert!(s.cells.windows(2).all(|w| w[0].index < w[1].index));
}

#[cfg(feature = "cli")]
mod cli {
    use std::process::Command;

    use super::common::kidym;

    fn dir(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("kidym-sweep-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// The CSV's rows: header and records.
    fn read(path: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
        let mut r = csv::Reader::from_path(path).unwrap();
        let header = r.headers().unwrap().iter().map(String::from).collect();
        let rows = r
            .records()
            .map(|x| x.unwrap().iter().map(String::from).collect())
            .collect();
        (header, rows)
    }

    #[test]
    fn kidym_sweep_cells_are_kidym_run_at_each_placement_bit_for_bit() {
        let d = dir("run");
        let csv_path = d.join("cells.csv");
        let o = kidym(&[
            "sweep",
            "models/welder.toml",
            "--motion",
            "spiral",
            "--samples",
            "101",
            "--base",
            "x=-0.2:0.2:3,y=0.1,yaw=-0.5:0.5:2",
            "--csv",
            csv_path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8(o.stdout).unwrap();
        assert!(
            text.contains("6 cells") && text.contains("Best: base at"),
            "{text}"
        );
        let (header, rows) = read(&csv_path);
        assert_eq!(rows.len(), 6);
        assert_eq!(
            &header[..7],
            ["index", "x", "y", "z", "yaw", "feasible", "selected"]
        );
        let col = |n: &str| header.iter().position(|h| h == n).unwrap();
        for row in &rows {
            let base = format!(
                "x={},y={},z={},yaw={}",
                row[col("x")],
                row[col("y")],
                row[col("z")],
                row[col("yaw")]
            );
            let o = kidym(&[
                "run",
                "models/welder.toml",
                "--motion",
                "spiral",
                "--samples",
                "101",
                "--base",
                &base,
                "--json",
            ]);
            let doc: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            let selected = doc["selected"].as_str().unwrap_or("");
            assert_eq!(row[col("selected")], selected, "{base}");
            for c in doc["configurations"].as_array().unwrap() {
                let name = c["name"].as_str().unwrap();
                let cell = &row[col(&format!("total-work_{name}"))];
                match c["total_work"].as_f64() {
                    Some(w) if c["feasible"] == true => {
                        let v: f64 = cell.parse().unwrap();
                        assert_eq!(v.to_bits(), w.abs().to_bits(), "{base} {name}");
                    }
                    _ => assert!(cell.is_empty(), "{base} {name}: {cell}"),
                }
            }
        }
    }

    #[test]
    fn kidym_sweep_says_what_is_wrong() {
        for (args, says) in [
            (vec!["--base", "x=0:1"], "error: --base `x=0:1`: expected"),
            (vec!["--base", "q=1"], "unknown axis `q`"),
            (vec!["--base", "x=0:1:2,"], "an empty axis"),
            (
                vec!["--base", "x=0", "--criterion", "work"],
                "unknown criterion",
            ),
        ] {
            let mut a = vec!["sweep", "models/welder.toml", "--motion", "spiral"];
            a.extend(args);
            let o = kidym(&a);
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(!o.status.success() && err.contains(says), "{a:?}: {err}");
        }
        let o = kidym(&[
            "sweep",
            "models/welder.toml",
            "--motion",
            "loop",
            "--base",
            "x=0",
        ]);
        assert!(String::from_utf8_lossy(&o.stderr).contains("the motions are: spiral"));
        let o = kidym(&[
            "run",
            "models/welder.toml",
            "--motion",
            "spiral",
            "--base",
            "x=0:1:2",
        ]);
        assert!(String::from_utf8_lossy(&o.stderr).contains("kidym run takes one"));
    }

    /// Ctrl-C (SIGINT) stops the sweep after the cells in progress; the CSV has every cell
    /// it reports done, each row whole.
    #[cfg(unix)]
    #[test]
    fn interrupted_sweep_keeps_the_written_cells() {
        let d = dir("int");
        let csv_path = d.join("cells.csv");
        let child = Command::new(env!("CARGO_BIN_EXE_kidym"))
            .args([
                "sweep",
                "models/welder.toml",
                "--motion",
                "spiral",
                "--samples",
                "1001",
                "--base",
                "x=-0.2:0.2:20,y=-0.2:0.2:20",
                "--csv",
                csv_path.to_str().unwrap(),
            ])
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        // wait for a few cells, then interrupt
        let start = std::time::Instant::now();
        while std::fs::read_to_string(&csv_path).map_or(0, |t| t.lines().count()) < 4 {
            assert!(start.elapsed().as_secs() < 120, "no cells written");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let kill = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{err}");
        let done: usize = err
            .split("interrupted after ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("{err}"));
        assert!(err.contains("of 400 cells"), "{err}");
        let (header, rows) = read(&csv_path);
        assert_eq!(rows.len(), done, "every cell done is in the CSV");
        assert!((3..400).contains(&done), "{done}");
        assert!(rows.iter().all(|r| r.len() == header.len()));
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            out.contains(&format!("Interrupted: {done} of 400 cells done")),
            "{out}"
        );
    }
}
