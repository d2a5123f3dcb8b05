//! The callgrind harness of the symbolic-rates experiment (docs/generated-code.md): an
//! ignored test that writes a standalone crate holding `ik_all`'s closed forms (generic:
//! run on `f64` and on jets) and the two symbolic-rates programs (on `f64`) as plain
//! straight-line functions, all written alike (no batched `atan2`, no `finish`), and a
//! `main` that runs one of them on 1000 random poses.
//!
//! ```text
//! KIDYM_RATES_HARNESS=/tmp/rates cargo test -p kidym-compiler --lib harness -- --ignored
//! cargo build --release --manifest-path /tmp/rates/Cargo.toml
//! valgrind --tool=callgrind --toggle-collect='*puma_jets_formulas*' \
//!     /tmp/rates/target/release/rates puma_jets_formulas
//! ```

use super::{Variant, build};
use crate::sym::{Arg, Op, Program};
use std::fmt::Write as _;

/// `program` as `pub fn name<S: Scalar>(x: &[S; inputs]) -> [S; outputs]`, one `let` per
/// instruction, by the evaluation rule of `sym::run`.
fn straight_line(p: &Program, name: &str) -> String {
    let arg = |a: Arg| match a {
        Arg::Slot(i) => format!("s{i}"),
        Arg::Input(i) => format!("x[{i}]"),
        Arg::Const(c) => format!("S::cst({c:?})"),
    };
    // a constant right operand takes the mixed operator
    let rhs = |a: Arg| match a {
        Arg::Const(c) => format!("{c:?}"),
        a => arg(a),
    };
    let mut s = format!(
        "#[inline(never)]\npub fn {name}<S: Scalar>(x: &[S; {}]) -> [S; {}] {{\n",
        p.inputs.len(),
        p.outputs.len()
    );
    for i in &p.instrs {
        let d = i.dst;
        let (a, b) = (arg(i.a), rhs(i.b));
        let e = match i.op {
            Op::Add => format!("{a} + {b}"),
            Op::Sub => format!("{a} - {b}"),
            Op::Mul => format!("{a} * {b}"),
            Op::Div => format!("{a} / {b}"),
            Op::Neg => format!("-{a}"),
            Op::Atan2 => format!("{a}.atan2({})", arg(i.b)),
            Op::Pow => format!("{a}.powf({})", arg(i.b)),
            Op::Call(f) => format!("{a}.{}()", f.name()),
            Op::Select => format!(
                "if {}.value() > 0.0 {{ {a} }} else {{ {} }}",
                arg(i.c),
                arg(i.b)
            ),
            Op::SinCos => {
                let _ = writeln!(s, "let (s{d}, s{}) = {a}.sin_cos();", d + 1);
                continue;
            }
        };
        let _ = writeln!(s, "let s{d} = {e};");
    }
    let outs: Vec<String> = p.outputs.iter().map(|&a| arg(a)).collect();
    let _ = writeln!(s, "[{}]\n}}", outs.join(", "));
    s
}

const MAIN: &str = r#"
use kidym_runtime::{Jet, Scalar};
use std::hint::black_box;

fn main() {
    let which = std::env::args().nth(1).expect("which function");
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        2.0 * ((seed >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    };
    let mut acc = 0.0;
    for _ in 0..1000 {
        // pose (unit quaternion), its rate and acceleration, eight hints
        let mut c = [0.0; 29];
        for v in c.iter_mut() {
            *v = rnd();
        }
        let n = (3..7).map(|i| c[i] * c[i]).sum::<f64>().sqrt();
        for i in 3..7 {
            c[i] /= n;
        }
        let values: [f64; 15] = std::array::from_fn(|i| if i < 7 { c[i] } else { c[14 + i] });
        let jets: [Jet; 15] = std::array::from_fn(|i| {
            if i < 7 { Jet::new(c[i], c[7 + i], c[14 + i]) } else { Jet::constant(c[14 + i]) }
        });
        acc += match which.as_str() {
            "puma_f64" => black_box(puma_values::<f64>(black_box(&values)))[0],
            "puma_jets" => black_box(puma_values::<Jet>(black_box(&jets)))[0].d2,
            "puma_directional" => black_box(puma_directional::<f64>(black_box(&c)))[100],
            "puma_jets_formulas" => black_box(puma_jets_formulas::<f64>(black_box(&c)))[100],
            "welder_f64" => black_box(welder_values::<f64>(black_box(&values)))[0],
            "welder_jets" => black_box(welder_values::<Jet>(black_box(&jets)))[0].d2,
            "welder_directional" => black_box(welder_directional::<f64>(black_box(&c)))[100],
            "welder_jets_formulas" => black_box(welder_jets_formulas::<f64>(black_box(&c)))[100],
            _ => panic!("unknown function {which}"),
        };
    }
    println!("{acc}");
}
"#;

#[test]
#[ignore = "writes the callgrind harness to $KIDYM_RATES_HARNESS"]
fn write_harness() {
    let Ok(dir) = std::env::var("KIDYM_RATES_HARNESS") else {
        panic!("set KIDYM_RATES_HARNESS to the directory to write");
    };
    let mut code = String::from("#![allow(clippy::all, unused)]\n");
    for (file, tag) in [("puma560.toml", "puma"), ("welder.toml", "welder")] {
        let (m, tree) = super::tests::model(file);
        let all = crate::ik::derive_programs(&m, &tree).unwrap().unwrap().all;
        code += &straight_line(&all, &format!("{tag}_values"));
        for (v, name) in [
            (Variant::Directional, "directional"),
            (Variant::JetFormulas, "jets_formulas"),
        ] {
            let p = build(&m, &tree, v).unwrap().unwrap();
            code += &straight_line(&p, &format!("{tag}_{name}"));
        }
    }
    code += MAIN;
    let runtime = format!("{}/../kidym-runtime", env!("CARGO_MANIFEST_DIR"));
    let manifest = format!(
        "[package]\nname = \"rates\"\nversion = \"0.0.0\"\nedition = \"2024\"\n\n[dependencies]\nkidym-runtime = {{ path = {runtime:?} }}\n\n[workspace]\n"
    );
    std::fs::create_dir_all(format!("{dir}/src")).unwrap();
    std::fs::write(format!("{dir}/Cargo.toml"), manifest).unwrap();
    std::fs::write(format!("{dir}/src/main.rs"), code).unwrap();
}
