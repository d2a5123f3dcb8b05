use super::*;
use crate::sym::{Arg, Func, Op, OpCount};

/// A shipped model and its joint tree.
pub(super) fn model(file: &str) -> (Model, JointTree) {
    let path = format!("{}/../models/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("model file");
    let m = crate::model::parse_model(&path, &text).unwrap_or_else(|d| panic!("{}", d.render()));
    let tree = JointTree::new(&m);
    (m, tree)
}

/// The `f64` arithmetic (add, mul, div, neg) that evaluating `program` on [`kidym_runtime::Jet`]
/// performs, by the jet's formulas (`kidym-runtime/src/jet.rs`, the scalar form of
/// `jet/pair.rs`): a constant right operand takes the mixed operation, every other operand is
/// a full jet (the hints too: `S::cst`).
fn jet_arithmetic(program: &Program) -> (usize, usize) {
    let (mut ops, mut jet_products) = (0, 0);
    for i in &program.instrs {
        let konst = matches!(i.b, Arg::Const(_));
        ops += match i.op {
            Op::Add | Op::Sub => {
                if konst {
                    1
                } else {
                    3
                }
            }
            Op::Mul => {
                if konst {
                    3
                } else {
                    jet_products += 1;
                    10
                }
            }
            Op::Div => {
                if konst {
                    3
                } else {
                    11
                }
            }
            Op::Neg => 3,
            // the chain rule of both: d1 f' (2), d1² once, f'' d1² + f' d2 (2 × 3)
            Op::SinCos => 9,
            // r, t1, t2 of `atan2_rates`
            Op::Atan2 => 18,
            Op::Call(Func::Sqrt | Func::RootOfSquare) => 7,
            Op::Call(Func::Abs) => 2,
            Op::Call(_) | Op::Select | Op::Pow => 0,
        };
    }
    (ops, jet_products)
}

/// The calls and selects of a program, by kind.
fn calls(program: &Program) -> String {
    let n = |op: Op| program.instrs.iter().filter(|i| i.op == op).count();
    format!(
        "{} atan2, {} sqrt, {} root_of_square, {} abs, {} sign, {} select, {} sin_cos",
        n(Op::Atan2),
        n(Op::Call(Func::Sqrt)),
        n(Op::Call(Func::RootOfSquare)),
        n(Op::Call(Func::Abs)),
        n(Op::Call(Func::Sign)),
        n(Op::Select),
        n(Op::SinCos)
    )
}

/// The counts docs/generated-code.md reports ("Symbolic rates of the IK"), per model:
/// `ik_all`'s arithmetic on `f64`; with the joint rates; with rates and accelerations by
/// `directional_all` twice; the same by the jets' formulas in one pass; and what the jets
/// compute at run time ([`jet_arithmetic`]) with their jet × jet products.
#[test]
fn counts() {
    for (file, expected) in [
        ("puma560.toml", [465, 1460, 3322, 3283, 3665, 244]),
        ("welder.toml", [499, 1531, 3440, 3406, 3791, 248]),
    ] {
        let (m, tree) = model(file);
        let all = crate::ik::derive_programs(&m, &tree).unwrap().unwrap().all;
        let of = |v: Variant| OpCount::of(&build(&m, &tree, v).unwrap().unwrap());
        let (values, rates, directional, jet_formulas) = (
            OpCount::of(&all),
            of(Variant::RatesOnly),
            of(Variant::Directional),
            of(Variant::JetFormulas),
        );
        let (jets, products) = jet_arithmetic(&all);
        eprintln!(
            "{file}:\n  values {values} ({})\n  + rates {rates}\n  + rates, accelerations {directional}\n  the same by the jets' formulas {jet_formulas}\n  jets at run time: {jets} arithmetic ({products} jet products)",
            calls(&all),
        );
        let got = [
            values.arithmetic(),
            rates.arithmetic(),
            directional.arithmetic(),
            jet_formulas.arithmetic(),
            jets,
            products,
        ];
        assert_eq!(got, expected, "{file}");
        // divisions: one reciprocal per division, sqrt and atan2 by the jets' formulas;
        // directional_all divides again in every derivative
        assert_eq!(
            (values.div, directional.div, jet_formulas.div),
            (11, 99, 46)
        );
        // the same transcendental calls: the derivatives need no new atan2 or sqrt but
        // for the one-sided rates of root_of_square
        assert_eq!(values.inverse_trig, jet_formulas.inverse_trig);
        assert_eq!(
            (values.sqrt, directional.sqrt, jet_formulas.sqrt),
            (20, 20, 24)
        );
    }
}

/// xorshift64: the same poses on every run, no dependency.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn sym(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }
}

/// The symbolic rates are the jets' (an independent evaluation: the chain rule at run time
/// through `Jet`'s own formulas) on random poses, rates and accelerations, wherever the jets'
/// are finite and the pose within reach.
#[test]
fn rates_agree_with_jets() {
    use kidym_runtime::Jet;
    for (file, variant) in [
        ("puma560.toml", Variant::Directional),
        ("welder.toml", Variant::Directional),
        ("puma560.toml", Variant::JetFormulas),
        ("welder.toml", Variant::JetFormulas),
    ] {
        let (m, tree) = model(file);
        let all = crate::ik::derive_programs(&m, &tree).unwrap().unwrap().all;
        let rates = build(&m, &tree, variant).unwrap().unwrap();
        let n_conf = all.outputs.len() / PER_CONFIGURATION;
        let hints = all.inputs.len() - POSE.len();
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let (mut worst, mut compared, mut same) = (0.0f64, 0usize, 0usize);
        for _ in 0..2000 {
            let p: Vec<f64> = (0..3).map(|_| 0.8 * rng.sym()).collect();
            let q: Vec<f64> = (0..4).map(|_| rng.sym()).collect();
            let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            let pose: Vec<f64> = p.into_iter().chain(q.iter().map(|x| x / n)).collect();
            let rate: Vec<f64> = (0..7).map(|_| rng.sym()).collect();
            let acc: Vec<f64> = (0..7).map(|_| rng.sym()).collect();
            let hint: Vec<f64> = (0..hints).map(|_| 3.0 * rng.sym()).collect();
            let jets: Vec<Jet> = (0..7)
                .map(|i| Jet::new(pose[i], rate[i], acc[i]))
                .chain(hint.iter().map(|&h| Jet::constant(h)))
                .collect();
            let mut out_j = vec![Jet::constant(0.0); all.outputs.len()];
            all.run(&jets, &mut Vec::new(), &mut out_j);
            let inputs: Vec<f64> = [pose.as_slice(), &rate, &acc, &hint].concat();
            let mut out_s = vec![0.0; rates.outputs.len()];
            rates.run(&inputs, &mut Vec::new(), &mut out_s);
            let (values, derivs) = out_s.split_at(all.outputs.len());
            let (qd, qdd) = derivs.split_at(6 * n_conf);
            for c in 0..n_conf {
                let out = &out_j[c * PER_CONFIGURATION..(c + 1) * PER_CONFIGURATION];
                let reach = out[6..9].iter().all(|e| e.v <= 0.0);
                for j in 0..6 {
                    let k = c * PER_CONFIGURATION + j;
                    assert_eq!(values[k].to_bits(), out_j[k].v.to_bits(), "{file}: value");
                    let jet = out_j[k];
                    if !(reach && jet.is_finite() && jet.d1.abs() < 1e3 && jet.d2.abs() < 1e5) {
                        continue;
                    }
                    let (s1, s2) = (qd[6 * c + j], qdd[6 * c + j]);
                    let e1 = (s1 - jet.d1).abs() / (1.0 + jet.d1.abs());
                    let e2 = (s2 - jet.d2).abs() / (1.0 + jet.d2.abs());
                    worst = worst.max(e1).max(e2);
                    same += usize::from(s1.to_bits() == jet.d1.to_bits());
                    same += usize::from(s2.to_bits() == jet.d2.to_bits());
                    compared += 1;
                }
            }
        }
        eprintln!(
            "{file} {variant:?}: {compared} joint rates compared, worst relative difference {worst:.1e}, {same} of {} parts bit for bit",
            2 * compared
        );
        assert!(compared > 10_000, "{file}: only {compared} compared");
        assert!(worst < 1e-12, "{file}: {worst:e}");
        // the jets' own formulas and order: their bits, where products are not fused
        if variant == Variant::JetFormulas && !cfg!(target_feature = "fma") {
            assert_eq!(same, 2 * compared, "{file}: not all bit for bit");
        }
    }
}
