//! The HTML pages (`kidym run --html`, `kidym view`) opened in a real browser: headless
//! Chromium, driven through the DevTools protocol (`html/cdp.rs`). The test is skipped with
//! a message only where Chromium is absent and this is not CI; `.ci/run` installs it.
//! Screenshots go to target/tmp/html/ (spiral-start.png, spiral-end.png, view.png).

mod common;
mod html {
    pub mod cdp;
}

use common::{kidym, kidym_ok};
use html::cdp::{self, Browser};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// The tests of this file run one at a time: the browser test counts frames, and the
/// others' runs of kidym would take the CPU from it.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

fn out_dir() -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("html");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Chromium, or `None` (with a message) where it is absent outside CI.
fn chromium() -> Option<PathBuf> {
    match cdp::find() {
        Some(p) => Some(p),
        None if std::env::var("CI").is_ok_and(|v| v == "true") => {
            panic!("Chromium is missing in CI: .ci/run installs it (apt-get install chromium)")
        }
        None => {
            eprintln!(
                "SKIPPED tests/html.rs browser test: no `chromium` on the PATH (install it: apt-get install chromium; or set CHROMIUM)"
            );
            None
        }
    }
}

/// `kidym fk` of `body` at the given rows of joint values: the positions.
fn fk(dir: &Path, name: &str, rows: &[Vec<f64>], body: &str) -> Vec<[f64; 3]> {
    let states = dir.join(format!("{name}-states.csv"));
    let mut text = String::from("q1,q2,q3,q4,q5,q6\n");
    for r in rows {
        let cells: Vec<String> = r.iter().map(|x| format!("{x:?}")).collect();
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    std::fs::write(&states, text).unwrap();
    let out = kidym_ok(&[
        "fk",
        "models/welder.toml",
        "--states",
        states.to_str().unwrap(),
        "--body",
        body,
    ]);
    out.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

/// The rows of a laws CSV (`kidym run --csv`): q1..q6 at the given sample indices.
fn joints_at(csv: &Path, rows: &[usize]) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(csv).unwrap();
    let lines: Vec<&str> = text.lines().skip(1).collect();
    rows.iter()
        .map(|&k| {
            lines[k]
                .split(',')
                .skip(1)
                .take(6)
                .map(|x| x.parse().unwrap())
                .collect()
        })
        .collect()
}

fn close(a: &Value, b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|i| (a[i].as_f64().unwrap() - b[i]).abs() <= tol)
}

#[test]
fn spiral_report_and_model_page_in_a_browser() {
    let _serial = serial();
    let Some(chromium) = chromium() else {
        return;
    };
    let dir = out_dir();
    let report = dir.join("spiral.html");
    let laws = dir.join("laws");
    let table = kidym_ok(&[
        "run",
        "models/welder.toml",
        "--motion",
        "spiral",
        "--html",
        report.to_str().unwrap(),
        "--csv",
        laws.to_str().unwrap(),
    ]);
    let selected = table
        .lines()
        .find_map(|l| l.strip_prefix("Selected: "))
        .and_then(|s| s.split(' ').next())
        .unwrap()
        .to_string();
    let size = std::fs::metadata(&report).unwrap().len();
    assert!(size < 2_000_000, "the spiral's report is {size} bytes");

    let mut b = Browser::launch(&chromium, &dir.join("profile"), 1400, 1000);
    b.open(&report);
    b.wait_for("window.kidymReport && kidymReport.ready");
    let r = "kidymReport";
    assert_eq!(b.eval(&format!("{r}.views")), json!(8));
    let names: Vec<String> =
        serde_json::from_value(b.eval(&format!("{r}.configurations"))).unwrap();
    assert_eq!(names.len(), 8);
    assert_eq!(
        b.eval("document.querySelectorAll('.cell').length"),
        json!(8)
    );

    // the canvas: every view drawn, and different at the end
    let start = b.eval(&format!("({r}.setTime(0), {r}.pixels())"));
    b.screenshot(&dir.join("spiral-start.png"));
    let end = b.eval(&format!("({r}.setTime(4), {r}.pixels())"));
    b.screenshot(&dir.join("spiral-end.png"));
    for i in 0..8 {
        let drawn = start[i]["drawn"].as_u64().unwrap();
        assert!(drawn > 2000, "view {i} has {drawn} drawn pixels at t = 0");
        assert_ne!(
            start[i]["hash"], end[i]["hash"],
            "view {i} is the same at t = 0 and T"
        );
    }

    // the drawn tool point = `kidym fk` of the laws at those times (samples 0, 250, 500, 875
    // of 1001 over 4 s: t = 0, 1, 2, 3.5 s)
    let samples = [0usize, 250, 500, 875];
    for (i, name) in names.iter().enumerate() {
        let q = joints_at(&laws.join(format!("{name}.csv")), &samples);
        let expected = fk(&dir, name, &q, "torch");
        for (&k, e) in samples.iter().zip(&expected) {
            let t = k as f64 * 0.004;
            let drawn = b.eval(&format!("({r}.setTime({t}), {r}.toolPoint({i}))"));
            assert!(
                close(&drawn, *e, 2e-5),
                "{name} at t = {t}: drawn {drawn}, fk {e:?}"
            );
        }
    }

    // one series per drive (and per coordinate, and the total work), the selection marked
    for i in 0..8 {
        assert_eq!(
            b.eval(&format!("{r}.seriesLabels({i}, 'drive')")),
            json!(["M1", "M2", "M3", "M4", "M5", "M6"])
        );
        assert_eq!(b.eval(&format!("{r}.seriesCount({i}, 'q')")), json!(6));
        assert_eq!(b.eval(&format!("{r}.seriesCount({i}, 'work')")), json!(7));
    }
    assert_eq!(b.eval(&format!("{r}.marked()")), json!([selected]));
    assert_eq!(b.eval(&format!("{r}.selected")), json!(selected));

    // all eight views animated: frames per second while playing
    // (frames counted while playing, in three windows of 1.5 s; the best is asserted: the
    // machine is shared, and another process's burst of work costs frames the page itself
    // does not — the windows and the page's own time per frame are printed)
    let mut windows = Vec::new();
    for _ in 0..3 {
        let fps = b.eval(&format!("{r}.fps(1500)")).as_f64().unwrap();
        let draw = b.eval(&format!("{r}.drawMs()")).as_f64().unwrap();
        windows.push((fps, draw));
    }
    let best = windows.iter().map(|w| w.0).fold(0.0, f64::max);
    eprintln!(
        "spiral report: {size} bytes; frames/s with 8 views in headless Chromium (and ms of the page's script and WebGL calls per frame): {windows:.1?}"
    );
    assert!(best >= 30.0, "frames per second: {windows:?}");
    assert!(b.errors.is_empty(), "console errors: {:?}", b.errors);

    // the model page: sliders move the arm, and it is where `kidym fk` puts it
    let view = dir.join("view.html");
    kidym_ok(&[
        "view",
        "models/welder.toml",
        "--html",
        view.to_str().unwrap(),
        "--pose",
        "0.6,0.15,0.6,0,0,1,0",
    ]);
    b.open(&view);
    b.wait_for("window.kidymView && kidymView.ready");
    let v = "kidymView";
    assert_eq!(b.eval(&format!("{v}.views")), json!(9));
    assert_eq!(b.eval(&format!("{v}.sliders")), json!(6));
    let before = b.eval(&format!("{v}.toolPoint(0)"));
    let pixels_before = b.eval(&format!("{v}.pixels()"));
    assert!(close(
        &before,
        fk(&dir, "view0", &[vec![0.0; 6]], "torch")[0],
        1e-5
    ));
    // move two sliders as a user does: set the value, fire `input`
    b.eval(
        "for (const [name, x] of [['q2', 0.5], ['q5', -0.7]]) { const s = document.querySelector(`input[data-coordinate=${name}]`); s.value = x; s.dispatchEvent(new Event('input')); }",
    );
    let q: Vec<f64> = serde_json::from_value(b.eval(&format!("{v}.q()"))).unwrap();
    assert!(
        (q[1] - 0.5).abs() < 0.01 && (q[4] + 0.7).abs() < 0.01,
        "{q:?}"
    );
    let after = b.eval(&format!("{v}.toolPoint(0)"));
    assert!(!close(
        &after,
        [
            before[0].as_f64().unwrap(),
            before[1].as_f64().unwrap(),
            before[2].as_f64().unwrap()
        ],
        1e-3
    ));
    // the page's own kinematics (from the model's steps) against the compiled body_poses
    assert!(
        close(
            &after,
            fk(&dir, "view1", std::slice::from_ref(&q), "torch")[0],
            1e-5
        ),
        "{after} at {q:?}"
    );
    let pixels_after = b.eval(&format!("{v}.pixels()"));
    assert_ne!(pixels_before[0]["hash"], pixels_after[0]["hash"]);
    assert_eq!(
        pixels_before[1]["hash"], pixels_after[1]["hash"],
        "only the sliders' view moves"
    );
    b.screenshot(&dir.join("view.png"));
    assert!(b.errors.is_empty(), "console errors: {:?}", b.errors);

    // a model without points and tool: the page says so and still draws the arm
    let two = dir.join("two_link.html");
    kidym_ok(&[
        "view",
        "tests/data/two_link.toml",
        "--html",
        two.to_str().unwrap(),
    ]);
    b.open(&two);
    b.wait_for("window.kidymView && kidymView.ready");
    let notes =
        b.eval("[...document.querySelectorAll('.note')].map((n) => n.textContent).join(' ')");
    assert!(
        notes.as_str().unwrap().contains("no named points"),
        "{notes}"
    );
    assert!(
        notes.as_str().unwrap().contains("no [ik] section"),
        "{notes}"
    );
    assert!(
        b.eval(&format!("{v}.pixels()"))[0]["drawn"]
            .as_u64()
            .unwrap()
            > 500
    );
    assert!(b.errors.is_empty(), "console errors: {:?}", b.errors);

    // every configuration infeasible at t = 0: the report says so
    let far = dir.join("far.toml");
    let text = std::fs::read_to_string("models/welder.toml").unwrap();
    std::fs::write(&far, text.replacen("xD = 0.6 ", "xD = 5.6 ", 1)).unwrap();
    let none = dir.join("far.html");
    let o = kidym(&[
        "run",
        far.to_str().unwrap(),
        "--motion",
        "spiral",
        "--html",
        none.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    b.open(&none);
    b.wait_for("window.kidymReport && kidymReport.ready");
    assert_eq!(b.eval(&format!("{r}.views")), json!(8));
    let banner = b.eval("document.getElementById('none-drawn')?.textContent ?? ''");
    assert!(
        banner.as_str().unwrap().contains("infeasible at t = 0"),
        "{banner}"
    );
    let status =
        b.eval("[...document.querySelectorAll('.cell .status')].map((s) => s.textContent)");
    for s in status.as_array().unwrap() {
        assert!(
            s.as_str().unwrap().starts_with("infeasible at t = 0 s"),
            "{s}"
        );
    }
    assert!(b.errors.is_empty(), "console errors: {:?}", b.errors);
}

#[test]
fn unwritable_report_path_is_a_clear_error() {
    let _serial = serial();
    let o = kidym(&[
        "run",
        "models/welder.toml",
        "--motion",
        "spiral",
        "--samples",
        "101",
        "--html",
        "/nonexistent-dir/report.html",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("error: cannot write the HTML report to `/nonexistent-dir/report.html`")
            && err.contains("= help: give --html a path in a directory that exists"),
        "{err}"
    );
    let o = kidym(&["view", "models/welder.toml", "--pose", "1,2,3"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--pose takes 7 numbers"));
    // a quaternion far from unit is shown normalised, and standard error says so
    // (`kidym ik` refuses it; the page normalised it without a word)
    let page = out_dir().join("view-norm2.html");
    let o = kidym(&[
        "view",
        "models/welder.toml",
        "--pose",
        "0.6,0.15,0.25,0,2,0,0",
        "--html",
        page.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("note: the orientation of --pose has norm 2, not 1: shown normalised"),
        "{err}"
    );
    let o = kidym(&[
        "view",
        "models/welder.toml",
        "--pose",
        "0.6,0.15,0.25,0,1,0,0",
        "--html",
        page.to_str().unwrap(),
    ]);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("note:"));
}

#[test]
fn figures_are_svg_of_every_configuration() {
    let _serial = serial();
    let dir = out_dir().join("figures");
    let _ = std::fs::remove_dir_all(&dir);
    kidym_ok(&[
        "run",
        "models/welder.toml",
        "--motion",
        "spiral",
        "--samples",
        "201",
        "--figures",
        dir.to_str().unwrap(),
    ]);
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).unwrap();
    // plotters writes each text on its own line between the tags
    let texts = |svg: &str| -> Vec<String> { svg.lines().map(|l| l.trim().to_string()).collect() };
    let poses = read("poses.svg");
    assert!(poses.starts_with("<svg"), "{}", &poses[..40]);
    let names = [
        "upper",
        "lower",
        "upper_flip",
        "lower_flip",
        "back_upper",
        "back_lower",
        "back_upper_flip",
        "back_lower_flip",
    ];
    for n in names {
        assert!(
            texts(&poses)
                .iter()
                .any(|l| l == n || l.starts_with(&format!("{n} "))),
            "poses.svg names {n}"
        );
        let laws = read(&format!("laws-{n}.svg"));
        for title in [
            "q, rad",
            "drive values, N·m",
            "power, W",
            "cumulative work, J",
        ] {
            assert!(laws.contains(title), "laws-{n}.svg: {title}");
        }
    }
    // six bars for each of the six feasible configurations, a legend entry per drive
    let work = read("work.svg");
    for d in ["M1", "M2", "M3", "M4", "M5", "M6"] {
        assert!(texts(&work).iter().any(|l| l == d), "work.svg: legend {d}");
    }
    assert!(
        work.contains("back_upper (infeasible)") && work.contains("back_lower_flip (selected)")
    );
    assert!(
        work.matches("<rect").count() >= 36 + 6,
        "{}",
        work.matches("<rect").count()
    );
}

#[path = "../examples/welder_spiral.rs"]
#[allow(dead_code)]
mod welder_spiral;

/// The data of a report page.
fn page_data(html: &str) -> Value {
    let start = html
        .find(r#"<script id="kidym-data" type="application/json">"#)
        .unwrap();
    let rest = &html[start..];
    let open = rest.find('>').unwrap() + 1;
    let close = rest.find("</script>").unwrap();
    serde_json::from_str(&rest[open..close]).unwrap()
}

#[test]
fn the_generated_code_writes_the_same_report_data() {
    let _serial = serial();
    let dir = out_dir();
    let cli = dir.join("spiral-cli.html");
    kidym_ok(&[
        "run",
        "models/welder.toml",
        "--motion",
        "spiral",
        "--html",
        cli.to_str().unwrap(),
    ]);
    let from_cli = page_data(&std::fs::read_to_string(&cli).unwrap());
    let generated = welder_spiral::report_html();
    std::fs::write(dir.join("spiral-generated.html"), &generated).unwrap();
    let from_code = page_data(&generated);
    // the interpreter and the generated code agree bit for bit, so the drawn frames and the
    // plotted laws (f32 in base64) are the same text
    let configs = from_cli["configurations"].as_array().unwrap();
    assert_eq!(configs.len(), 8);
    for (a, b) in configs
        .iter()
        .zip(from_code["configurations"].as_array().unwrap())
    {
        assert_eq!(a["name"], b["name"]);
        for key in ["t", "frames", "series", "total_work", "reason"] {
            assert_eq!(a[key], b[key], "{} {key}", a["name"]);
        }
    }
    assert_eq!(from_cli["table"], from_code["table"]);
    assert_eq!(from_cli["selected"], from_code["selected"]);
}
