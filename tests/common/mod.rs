//! Helpers shared by the integration tests: a small deterministic RNG, a generator of
//! random tree models that use every element kind, and the `kidym` binary's launcher.
#![allow(dead_code)]

pub mod cargo;
pub mod chain;
pub mod humanoid;

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::process::{Command, Output};

/// Largest position error (m) and rotation-matrix entry error between two poses.
pub fn pose_error(a: &kidym::runtime::Pose<f64>, b: &kidym::runtime::Pose<f64>) -> (f64, f64) {
    let dp = (0..3)
        .map(|i| (a.position[i] - b.position[i]).abs())
        .fold(0.0, f64::max);
    let (ra, rb) = (a.rotation(), b.rotation());
    let dr = (0..9)
        .map(|k| (ra[k / 3][k % 3] - rb[k / 3][k % 3]).abs())
        .fold(0.0, f64::max);
    (dp, dr)
}

/// Largest difference of two joint vectors modulo 2π.
pub fn angle_distance(a: &[f64; 6], b: &[f64]) -> f64 {
    (0..6)
        .map(|i| {
            let d = (a[i] - b[i]).rem_euclid(2.0 * PI);
            d.min(2.0 * PI - d)
        })
        .fold(0.0, f64::max)
}

/// Runs the `kidym` binary (this package's) with `args`, from the repository root.
pub fn kidym(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kidym"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("the kidym binary runs")
}

/// Runs `kidym`, asserts that it succeeded (showing its standard error if not) and returns
/// its standard output.
pub fn kidym_ok(args: &[&str]) -> String {
    let o = kidym(args);
    assert!(
        o.status.success(),
        "kidym {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// SplitMix64: deterministic, good enough for test inputs.
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Rng(seed ^ 0x9E37_79B9_7F4A_7C15)
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// True with probability p.
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    /// A vector of n values in [lo, hi).
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.range(lo, hi)).collect()
    }
}

/// A random state: (t, q, q̇, q̈).
pub fn random_state(rng: &mut Rng, dof: usize) -> (f64, Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        rng.range(0.0, 5.0),
        rng.vec(dof, -PI, PI),
        rng.vec(dof, -2.0, 2.0),
        rng.vec(dof, -3.0, 3.0),
    )
}

/// A random central inertia tensor of a rigid body: principal moments satisfying the
/// triangle inequality, turned by a random rotation; as the six components
/// `[Jxx, Jyy, Jzz, Jxy, Jyz, Jxz]`.
pub fn random_inertia(rng: &mut Rng) -> [f64; 6] {
    // Moments of a random box: always a rigid body's.
    let (a, b, c) = (
        rng.range(0.05, 0.5),
        rng.range(0.05, 0.5),
        rng.range(0.05, 0.5),
    );
    let m = rng.range(0.5, 3.0);
    let d = [
        m * (b * b + c * c) / 12.0,
        m * (a * a + c * c) / 12.0,
        m * (a * a + b * b) / 12.0,
    ];
    let axis = nalgebra::Vector3::new(
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0) + 1e-3,
    );
    let r = nalgebra::Rotation3::from_axis_angle(
        &nalgebra::Unit::new_normalize(axis),
        rng.range(0.0, PI),
    );
    let j = r.matrix()
        * nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::from(d))
        * r.matrix().transpose();
    [
        j[(0, 0)],
        j[(1, 1)],
        j[(2, 2)],
        j[(0, 1)],
        j[(1, 2)],
        j[(0, 2)],
    ]
}

fn num(x: f64) -> String {
    format!("{x:?}")
}

/// A random tree model (as a model file's text) with revolute and prismatic joints, fixed
/// bodies, general axes, affine joint arguments, and every element kind.
pub fn random_tree_model(seed: u64) -> String {
    let mut rng = Rng::new(seed);
    let nbodies = 3 + rng.below(5);
    let mut coords: Vec<String> = Vec::new();
    let mut bodies = String::new();
    let mut body_names: Vec<String> = Vec::new();
    for b in 0..nbodies {
        let name = format!("b{b}");
        let parent = if b == 0 || rng.chance(0.3) {
            "base".to_string()
        } else {
            body_names[rng.below(b)].clone()
        };
        // 0, 1 or 2 joints in this body's frame.
        let njoints = match rng.below(10) {
            0 => 0,
            1 => 2,
            _ => 1,
        };
        let mut steps: Vec<String> = Vec::new();
        let nconst = 1 + rng.below(3);
        for _ in 0..nconst {
            steps.push(constant_step(&mut rng));
        }
        for _ in 0..njoints {
            let q = format!("q{}", coords.len() + 1);
            let arg = match rng.below(4) {
                0 => q.clone(),
                1 => format!("-{q}"),
                2 => format!("{q} - pi/2"),
                _ => format!(
                    "{} * {q} + {}",
                    num(rng.range(0.5, 2.0)),
                    num(rng.range(-1.0, 1.0))
                ),
            };
            let step = match rng.below(9) {
                0 => format!("tx({arg})"),
                1 => format!("tz({arg})"),
                2 => {
                    let a = rng.vec(3, -1.0, 1.0);
                    format!("ta({}, {}, {}, {arg})", num(a[0]), num(a[1]), num(a[2]))
                }
                3 | 4 => {
                    let a = rng.vec(3, -1.0, 1.0);
                    format!("ra({}, {}, {}, {arg})", num(a[0]), num(a[1]), num(a[2]))
                }
                5 => format!("rx({arg})"),
                6 => format!("ry({arg})"),
                _ => format!("rz({arg})"),
            };
            let pos = rng.below(steps.len() + 1);
            steps.insert(pos, step);
            coords.push(q);
            steps.push(constant_step(&mut rng));
        }
        let mass = if rng.chance(0.15) {
            0.0
        } else {
            rng.range(0.2, 4.0)
        };
        let c = rng.vec(3, -0.3, 0.3);
        let j = random_inertia(&mut rng);
        let _ = writeln!(
            bodies,
            "[[body]]\nname = \"{name}\"\nparent = \"{parent}\"\nframe = \"{}\"\nmass = {}\ncenter = [{}, {}, {}]\ninertia = [{}]\n",
            steps.join(" "),
            num(mass),
            num(c[0]),
            num(c[1]),
            num(c[2]),
            j.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
        );
        body_names.push(name);
    }
    // At least one coordinate: add a slider to the last body if there is none.
    if coords.is_empty() {
        coords.push("q1".into());
        let _ = writeln!(
            bodies,
            "[[body]]\nname = \"slider\"\nparent = \"base\"\nframe = \"tx(q1)\"\nmass = 1.0\n"
        );
        body_names.push("slider".into());
    }
    let mut elements = String::new();
    for (i, q) in coords.iter().enumerate() {
        let _ = writeln!(
            elements,
            "[[element]]\nkind = \"drive\"\nname = \"D{}\"\ncoordinate = \"{q}\"\n",
            i + 1
        );
        if rng.chance(0.5) {
            let _ = writeln!(
                elements,
                "[[element]]\nkind = \"spring\"\ncoordinate = \"{q}\"\nstiffness = {}\nrest = {}\n",
                num(rng.range(0.5, 20.0)),
                num(rng.range(-0.5, 0.5))
            );
        }
        if rng.chance(0.5) {
            let _ = writeln!(
                elements,
                "[[element]]\nkind = \"damper\"\ncoordinate = \"{q}\"\ncoefficient = {}\n",
                num(rng.range(0.01, 2.0))
            );
        }
        if rng.chance(0.4) {
            let _ = writeln!(
                elements,
                "[[element]]\nkind = \"friction\"\ncoordinate = \"{q}\"\npositive = {}\nnegative = {}\n",
                num(rng.range(0.0, 1.0)),
                num(rng.range(0.0, 1.0))
            );
        }
        if rng.chance(0.5) {
            let _ = writeln!(
                elements,
                "[[element]]\nkind = \"rotor\"\ndrive = \"D{}\"\ninertia = {}\nratio = {}\nviscous = {}\ncoulomb = [{}, {}]\n",
                i + 1,
                num(rng.range(1e-5, 1e-3)),
                num(rng.range(-80.0, 80.0)),
                num(rng.range(0.0, 1e-3)),
                num(rng.range(0.0, 0.05)),
                num(rng.range(0.0, 0.05))
            );
        }
    }
    for k in 0..(1 + rng.below(2)) {
        let body = &body_names[rng.below(body_names.len())];
        let q = &coords[rng.below(coords.len())];
        let frame = if rng.chance(0.5) { "world" } else { "body" };
        let at = rng.vec(3, -0.2, 0.2);
        let _ = writeln!(
            elements,
            "[[element]]\nkind = \"force\"\nname = \"P{k}\"\nbody = \"{body}\"\nat = [{}, {}, {}]\nforce = [\"{} * sin(t)\", \"{} * cos({q})\", {}]\nmoment = [0, \"0.1 * t\", \"{} * {q}\"]\nframe = \"{frame}\"\n",
            num(at[0]),
            num(at[1]),
            num(at[2]),
            num(rng.range(-5.0, 5.0)),
            num(rng.range(-5.0, 5.0)),
            num(rng.range(-5.0, 5.0)),
            num(rng.range(-1.0, 1.0))
        );
    }
    let g = [rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), -9.81];
    let quoted: Vec<String> = coords.iter().map(|c| format!("\"{c}\"")).collect();
    format!(
        "[model]\nname = \"tree{seed}\"\ncoordinates = [{}]\ngravity = [{}, {}, {}]\n\n{bodies}{elements}",
        quoted.join(", "),
        num(g[0]),
        num(g[1]),
        num(g[2])
    )
}

fn constant_step(rng: &mut Rng) -> String {
    match rng.below(8) {
        0 => format!("tx({})", num(rng.range(-0.5, 0.5))),
        1 => format!("ty({})", num(rng.range(-0.5, 0.5))),
        2 => format!("tz({})", num(rng.range(-0.5, 0.5))),
        3 => "rx(pi/2)".into(),
        4 => format!("ry({})", num(rng.range(-PI, PI))),
        5 => "rz(-pi/2)".into(),
        6 => {
            let a = rng.vec(3, -1.0, 1.0);
            format!(
                "ra({}, {}, {}, {})",
                num(a[0]),
                num(a[1]),
                num(a[2]),
                num(rng.range(-PI, PI))
            )
        }
        _ => {
            let a = rng.vec(3, -1.0, 1.0);
            format!(
                "ta({}, {}, {}, {})",
                num(a[0]),
                num(a[1]),
                num(a[2]),
                num(rng.range(-0.4, 0.4))
            )
        }
    }
}

/// Largest |a − b| over the slices, relative to `1 + max |b|`.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let scale = 1.0 + b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}
