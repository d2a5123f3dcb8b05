//! The machinery of the mutation fuzzers (`tests/fuzz.rs` for model files,
//! `tests/fuzz_urdf.rs` for URDF): a deterministic mutator of text, and worker subprocesses
//! under a memory limit supervised for panics, signals and hangs. A fuzzer gives its corpus,
//! its tokens and numbers, and what one input goes through.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// One input may take this long before it counts as a hang.
pub const HANG: Duration = Duration::from_secs(30);
/// A worker's address space (ulimit -v, KiB): a runaway allocation is a finding, not a
/// machine out of memory.
pub const MEMORY_KIB: u64 = 4_000_000;

/// xorshift64*: deterministic, so a mutant is its seed and index.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64, index: u64) -> Rng {
        Rng((seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15)).max(1))
    }
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    pub fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

/// The seed files under `dirs` (relative to the repository) whose name ends in `ext`,
/// sorted by path.
pub fn corpus(dirs: &[&str], ext: &str) -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in dirs {
        let Ok(entries) = std::fs::read_dir(root.join(dir)) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.extension().is_some_and(|x| x == ext)
                && let Ok(text) = std::fs::read_to_string(&p)
            {
                files.push((format!("{dir}/{}", e.file_name().to_string_lossy()), text));
            }
        }
    }
    files.sort();
    files
}

/// What a fuzzer mutates with.
pub struct Mutator<'a> {
    /// Every seed file, `(path, text)`.
    pub corpus: &'a [(String, String)],
    /// Whether a seed is valid (a gentle mutant starts from one).
    pub valid: fn(&str) -> bool,
    /// Tokens a mutation inserts.
    pub tokens: &'a [&'a str],
    /// Numbers a mutation puts in place of a number.
    pub numbers: &'a [&'a str],
}

impl Mutator<'_> {
    /// Mutant `index` of seed `seed`: a corpus file with one to four mutations — a deleted
    /// range, a duplicated, removed or swapped line, a number replaced, a token inserted, a
    /// slice of another file. Half start from a valid file with a single mutation (a changed
    /// number half the time), so that many mutants get past the first checks.
    pub fn mutant(&self, seed: u64, index: u64) -> (String, String) {
        let corpus = self.corpus;
        let mut rng = Rng::new(seed, index);
        let valid: Vec<&(String, String)> =
            corpus.iter().filter(|(n, _)| (self.valid)(n)).collect();
        let gentle = rng.below(2) == 0 && !valid.is_empty();
        let (name, text) = if gentle {
            valid[rng.below(valid.len())]
        } else {
            &corpus[rng.below(corpus.len())]
        };
        let mut b = text.clone().into_bytes();
        let mutations = if gentle { 1 } else { 1 + rng.below(4) };
        for _ in 0..mutations {
            let at = rng.below(b.len() + 1);
            let kind = if gentle && rng.below(2) == 0 {
                3
            } else {
                rng.below(8)
            };
            match kind {
                0 => {
                    let end = (at + 1 + rng.below(24)).min(b.len());
                    b.drain(at.min(end)..end);
                }
                1 | 2 | 5 => {
                    let mut lines: Vec<Vec<u8>> =
                        b.split(|&c| c == b'\n').map(<[u8]>::to_vec).collect();
                    let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
                    match rng.below(3) {
                        0 => {
                            let l = lines[i].clone();
                            lines.insert(j, l);
                        }
                        1 if lines.len() > 1 => {
                            lines.remove(i);
                        }
                        _ => lines.swap(i, j),
                    }
                    b = lines.join(&b'\n');
                }
                3 => {
                    // the next number at or after `at`
                    if let Some(start) = (at..b.len()).find(|&k| b[k].is_ascii_digit()) {
                        let end = (start..b.len())
                            .find(|&k| !(b[k].is_ascii_alphanumeric() || b[k] == b'.'))
                            .unwrap_or(b.len());
                        let n = self.numbers[rng.below(self.numbers.len())].as_bytes();
                        b.splice(start..end, n.iter().copied());
                    }
                }
                4 | 6 => {
                    let t = self.tokens[rng.below(self.tokens.len())].as_bytes();
                    b.splice(at..at, t.iter().copied());
                }
                _ => {
                    let (_, other) = &corpus[rng.below(corpus.len())];
                    let o = other.as_bytes();
                    let s = rng.below(o.len() + 1);
                    let e = (s + rng.below(200)).min(o.len());
                    b.splice(at..at, o[s..e].iter().copied());
                }
            }
        }
        (
            format!("{name}#{index}"),
            String::from_utf8_lossy(&b).into_owned(),
        )
    }
}

/// A fuzzing campaign: how its test binary becomes a worker, which environment variables
/// set its size and seed, and how its results are named.
pub struct Campaign {
    /// Set in a worker: `seed:start:count:dir`.
    pub worker_env: &'static str,
    /// The `#[test]` that calls [`worker`].
    pub worker_test: &'static str,
    /// The variable with the number of mutants, and its default (what CI runs).
    pub mutants_env: (&'static str, u64),
    /// The variable with the seed (default 1).
    pub seed_env: &'static str,
    /// Prefix of the work directory under `target/` and of the summary line.
    pub name: &'static str,
    /// What an accepted mutant went through, for the summary line.
    pub accepted: &'static str,
    /// At least one mutant in this many must be accepted, or the run tested only the
    /// front end; and the assertion's words for that.
    pub accepted_at_least: (u64, &'static str),
    /// The mutants' name in the failure message.
    pub what: &'static str,
    /// A saved finding's file name before `-{index}`, and its extension.
    pub finding_file: (&'static str, &'static str),
}

/// The worker: runs its range of mutants, writing the index about to run to `dir/progress`
/// and each finding to `dir/findings`; `exercise` says whether the input was accepted, or
/// `Err` for a finding that is not a panic. Does nothing outside a fuzzing run.
pub fn worker(
    c: &Campaign,
    mutant: impl Fn(u64, u64) -> (String, String),
    exercise: impl Fn(&str, &str) -> Result<bool, String> + std::panic::RefUnwindSafe,
) {
    let Ok(spec) = std::env::var(c.worker_env) else {
        return;
    };
    let parts: Vec<&str> = spec.splitn(4, ':').collect();
    let [seed, start, count, dir] = parts[..] else {
        panic!("{}={spec}", c.worker_env);
    };
    let (seed, start, count): (u64, u64, u64) = (
        seed.parse().expect("seed"),
        start.parse().expect("start"),
        count.parse().expect("count"),
    );
    let dir = PathBuf::from(dir);
    std::panic::set_hook(Box::new(|_| {}));
    let mut findings = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(dir.join("findings"))
        .expect("a findings file");
    let mut accepted = 0u64;
    for i in start..start + count {
        std::fs::write(dir.join("progress"), i.to_string()).expect("a progress file");
        let (name, text) = mutant(seed, i);
        let outcome = std::panic::catch_unwind(|| exercise(&name, &text));
        let finding = match outcome {
            Ok(Ok(true)) => {
                accepted += 1;
                continue;
            }
            Ok(Ok(false)) => continue,
            Ok(Err(e)) => e,
            Err(p) => {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                format!("panic: {msg}")
            }
        };
        let _ = writeln!(findings, "{i}\t{}", finding.replace('\n', " "));
    }
    let _ = writeln!(
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(dir.join("accepted"))
            .expect("a count file"),
        "{accepted}"
    );
    std::fs::write(dir.join("progress"), "done").expect("a progress file");
}

/// A worker subprocess on mutants `start..start + count`.
fn spawn(c: &Campaign, seed: u64, start: u64, count: u64, dir: &Path) -> Child {
    let exe = std::env::current_exe().expect("the test binary");
    let _ = std::fs::remove_file(dir.join("progress"));
    Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {MEMORY_KIB}; exec \"$0\" --exact {} --test-threads=1 --quiet",
            c.worker_test
        ))
        .arg(exe)
        .env(
            c.worker_env,
            format!("{seed}:{start}:{count}:{}", dir.display()),
        )
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("a worker starts")
}

/// Runs mutants `range` in workers, restarting after a crash or a hang (the crash's own
/// count of accepted mutants is lost with it).
/// The findings, one line each (`index <tab> what`), and how many mutants were accepted.
fn supervise(
    c: &Campaign,
    seed: u64,
    range: std::ops::Range<u64>,
    dir: &Path,
) -> (Vec<String>, u64) {
    std::fs::create_dir_all(dir).expect("a work directory");
    let _ = std::fs::remove_file(dir.join("findings"));
    let _ = std::fs::remove_file(dir.join("accepted"));
    let mut findings = Vec::new();
    let mut start = range.start;
    while start < range.end {
        let mut child = spawn(c, seed, start, range.end - start, dir);
        let (mut last, mut since) = (String::new(), Instant::now());
        let status = loop {
            if let Some(status) = child.try_wait().expect("the worker's status") {
                break Some(status);
            }
            let now = std::fs::read_to_string(dir.join("progress")).unwrap_or_default();
            if now != last {
                (last, since) = (now, Instant::now());
            } else if since.elapsed() > HANG {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let progress = std::fs::read_to_string(dir.join("progress")).unwrap_or_default();
        match (status, progress.parse::<u64>()) {
            (Some(s), _) if s.success() && progress == "done" => break,
            (status, Ok(i)) => {
                let what = match status {
                    Some(s) => format!("the worker died: {s} (signal, abort or out of memory)"),
                    None => format!("hang: more than {} s", HANG.as_secs()),
                };
                findings.push(format!("{i}\t{what}"));
                start = i + 1;
            }
            (status, Err(_)) => {
                findings.push(format!("{start}\tthe worker failed to start: {status:?}"));
                break;
            }
        }
    }
    if let Ok(text) = std::fs::read_to_string(dir.join("findings")) {
        findings.extend(text.lines().map(str::to_string));
    }
    let accepted = std::fs::read_to_string(dir.join("accepted")).unwrap_or_default();
    let accepted = accepted.lines().filter_map(|l| l.parse::<u64>().ok()).sum();
    (findings, accepted)
}

/// Mutants `0..mutants` of `seed` on two supervised workers, in `work` (removed after):
/// the findings and how many mutants were accepted.
pub fn run(c: &Campaign, seed: u64, mutants: u64, work: &Path) -> (Vec<String>, u64) {
    let half = mutants / 2;
    let ranges = [0..half, half..mutants];
    let results: Vec<(Vec<String>, u64)> = std::thread::scope(|s| {
        let handles: Vec<_> = ranges
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let dir = work.join(k.to_string());
                s.spawn(move || supervise(c, seed, r.clone(), &dir))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a supervisor"))
            .collect()
    });
    let _ = std::fs::remove_dir_all(work);
    let accepted = results.iter().map(|r| r.1).sum();
    (results.into_iter().flat_map(|r| r.0).collect(), accepted)
}

/// The campaign's test (does nothing in a worker): its mutants on two workers, a summary on
/// standard error; it fails if too few mutants were accepted, or on any finding, with every
/// finding's input saved under `target/fuzz-findings/` so that it can be reproduced.
pub fn drive(c: &Campaign, mutant: impl Fn(u64, u64) -> (String, String)) {
    if std::env::var(c.worker_env).is_ok() {
        return;
    }
    let mutants = env_number(c.mutants_env.0, c.mutants_env.1);
    let seed = env_number(c.seed_env, 1);
    let target = Path::new(env!("CARGO_MANIFEST_DIR")).join("target");
    let work = target.join(format!("{}-work-{}", c.name, std::process::id()));
    let (findings, accepted) = run(c, seed, mutants, &work);
    eprintln!(
        "{}: {mutants} mutants of seed {seed}, {accepted} {}, {} findings",
        c.name,
        c.accepted,
        findings.len()
    );
    let (per, words) = c.accepted_at_least;
    assert!(
        accepted * per > mutants,
        "only {accepted} of {mutants} mutants {words}"
    );
    if findings.is_empty() {
        return;
    }
    let saved = target.join("fuzz-findings");
    std::fs::create_dir_all(&saved).expect("a findings directory");
    let (stem, ext) = c.finding_file;
    for f in &findings {
        if let Some(i) = f.split('\t').next().and_then(|i| i.parse::<u64>().ok()) {
            let _ = std::fs::write(
                saved.join(format!("{stem}{seed}-{i}.{ext}")),
                mutant(seed, i).1,
            );
        }
    }
    panic!(
        "{} of {mutants} {} (seed {seed}) found problems; inputs in {}:\n{}",
        findings.len(),
        c.what,
        saved.display(),
        findings.join("\n")
    );
}

/// A number from the environment, or `default`.
fn env_number(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}
