//! Inputs at and beyond the compiler's limits (issue 9): long flat chains, constants that
//! fold to infinity, chains of motion helpers. Each is either compiled — through the macro
//! and the interpreter alike — or refused with a located message (snapshotted), never a
//! stack overflow, a panic or a blow-up in time or memory.

use kidym::compiler::compile;

/// The two-link arm of `tests/data/two_link.toml` with `from` replaced by `to`.
fn two_link_with(from: &str, to: &str) -> String {
    let base = include_str!("data/two_link.toml");
    assert!(base.contains(from), "no `{from}` in two_link.toml");
    base.replacen(from, to, 1)
}

/// The rendered diagnostics of a model that must not compile.
fn refused(name: &str, text: &str) -> String {
    match compile(name, text) {
        Ok(_) => panic!("{name} compiled"),
        Err(d) => d.render(),
    }
}

mod long_chains {
    use super::*;

    /// A sum of 52 000 terms and a product of 52 000 factors (the fuzzing campaign's inputs
    /// that overflowed the stack of `kidym check`): refused where the chain passes the limit.
    #[test]
    fn beyond_the_limit_is_a_located_error_not_a_stack_overflow() {
        let sum = two_link_with("l1 = 0.5", &format!("l1 = \"0.5{}\"", "+0".repeat(52_000)));
        let text = refused("sum.toml", &sum);
        assert!(text.contains("sum.toml:8:"), "{text}");
        assert!(text.contains("more than 500 operations deep"), "{text}");
        assert!(text.len() < 2_000, "{} bytes", text.len());
        insta::assert_snapshot!("sum_of_52000_terms", text);

        let product = two_link_with("rz(q1)", &format!("ry(q1{})", "*1".repeat(52_000)));
        let text = refused("product.toml", &product);
        assert!(text.contains("product.toml:13:"), "{text}");
        assert!(text.contains("more than 500 operations deep"), "{text}");
    }

    /// Just below the limit, a sum of 498 terms compiles, and the interpreter agrees with a
    /// direct sum.
    #[test]
    fn below_the_limit_compiles_and_evaluates() {
        let text = include_str!("data/long_chain.toml");
        let model = compile("long_chain.toml", text).expect("a 498-term law compiles");
        let f = model
            .function("inverse_dynamics")
            .expect("inverse dynamics");
        let t = 0.3;
        let mut out = vec![0.0; f.program.outputs.len()];
        let mut slots = Vec::new();
        // inputs: t, q (2), q̇ (2), q̈ (2)
        f.program
            .run(&[t, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], &mut slots, &mut out);
        let push: f64 = (1..499).map(|k| (k as f64 * t).sin()).sum();
        // the push acts along y at the forearm's joint, l1 = 0.5 m from the first axis
        assert!(
            (out[0].abs() - 0.5 * push.abs()).abs() < 1e-9 * push.abs(),
            "{out:?} {push}"
        );
        assert!(out[1].abs() < 1e-12, "{out:?}");
    }

    /// The same file through the macro: rustc compiles the generated code (one `let` per
    /// operation, so the emitted expressions stay shallow whatever the chain's length).
    mod through_the_macro {
        kidym::model!("tests/data/long_chain.toml");

        #[test]
        fn the_generated_code_compiles_and_agrees() {
            let t = 0.3;
            let d = two_link::inverse_dynamics(t, &[0.0; 2], &[0.0; 2], &[0.0; 2]);
            let push: f64 = (1..499).map(|k| (k as f64 * t).sin()).sum();
            assert!(
                (d[0].abs() - 0.5 * push.abs()).abs() < 1e-9 * push.abs(),
                "{d:?}"
            );
        }
    }
}

mod motion_helpers {
    use super::*;

    const WELDER: &str = include_str!("../models/welder.toml");
    const LET: &str = "let = { tau = \"t / T\",";

    /// The welder with `chain` (helpers `name = "law"`) before its own, and `tau` defined as
    /// `tau`.
    fn welder_with(chain: &[(String, String)], tau: &str) -> String {
        assert!(
            WELDER.contains(LET),
            "the welder's motion starts with `{LET}`"
        );
        let lets: String = chain
            .iter()
            .map(|(n, l)| format!("{n} = \"{l}\", "))
            .collect();
        WELDER.replacen(LET, &format!("let = {{ {lets}tau = \"{tau}\","), 1)
    }

    /// The spiral's pose at a few instants, by the interpreter's program.
    fn spiral(text: &str) -> Vec<f64> {
        let model = compile("welder.toml", text).expect("the welder compiles");
        let f = model.function("motion_spiral").expect("the spiral");
        let (mut slots, mut out) = (Vec::new(), vec![0.0; f.program.outputs.len()]);
        let mut all = Vec::new();
        for t in [0.0, 0.7, 1.9, 4.0] {
            f.program.run(&[t], &mut slots, &mut out);
            all.extend_from_slice(&out);
        }
        all
    }

    /// `u_k = (u_{k-1} + u_{k-1})/2`, 60 times: each helper used twice by the next, so a copy
    /// per use was 2^60 copies (20 helpers took 15 s and 1.2 GB). Shared, the chain costs
    /// its length, and (x + x)/2 = x exactly, so the motion is the welder's own.
    #[test]
    fn helpers_used_twice_by_the_next_stay_linear() {
        let mut chain = vec![("u0".to_string(), "t / T".to_string())];
        for k in 1..=60 {
            chain.push((format!("u{k}"), format!("(u{} + u{})/2", k - 1, k - 1)));
        }
        let started = std::time::Instant::now();
        let got = spiral(&welder_with(&chain, "u60"));
        // a hang detector, not a timing: the copying took 2^60 steps
        assert!(started.elapsed().as_secs() < 60, "{:?}", started.elapsed());
        assert_eq!(got, spiral(WELDER));
    }

    /// A linear chain of 10 000 helpers (a copy per use was quadratic: out of memory): each
    /// adds a ten-thousandth of t/T, so `tau` is t/T up to rounding.
    #[test]
    fn ten_thousand_chained_helpers_compile() {
        let mut chain = vec![("v0".to_string(), "0".to_string())];
        for k in 1..=10_000 {
            chain.push((format!("v{k}"), format!("v{} + t / T / 10000", k - 1)));
        }
        let text = welder_with(&chain, "v10000");
        assert!(text.len() > 250_000);
        let started = std::time::Instant::now();
        let got = spiral(&text);
        assert!(started.elapsed().as_secs() < 60, "{:?}", started.elapsed());
        for (a, b) in got.iter().zip(spiral(WELDER)) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    }

    /// A helper of another motion is not a name of this one (each motion's helpers are its
    /// own: they are numbered per motion).
    #[test]
    fn a_motion_does_not_see_the_helpers_of_another() {
        let mut text = WELDER.to_string();
        let at = text.find("\n[[motion]]").expect("the welder has a motion");
        let second = &text[at..].replace("name = \"spiral\"", "name = \"again\"");
        let second = second.replacen(LET, "let = {", 1);
        text.push('\n');
        text.push_str(&second);
        let rendered = refused("welder.toml", &text);
        assert!(rendered.contains("undefined name `tau`"), "{rendered}");
    }
}

mod non_finite_constants {
    use super::*;

    /// The two-link arm with a push whose y component is `law`.
    fn pushed(law: &str) -> String {
        format!(
            "{}\n[[element]]\nkind = \"force\"\nbody = \"fore\"\nforce = [0, \"{law}\", 0]\n",
            include_str!("data/two_link.toml")
        )
    }

    /// Each of the campaign's inputs that panicked in the emitter ("assertion failed:
    /// f.is_finite()") is refused at the expression, or the number, that overflows.
    #[test]
    fn are_refused_where_they_overflow() {
        let welder = include_str!("../models/welder.toml");
        let cases = [
            ("force_divides_by_zero", pushed("1/0"), "1/0"),
            ("force_sqrt_of_negative", pushed("sqrt(-1)"), "sqrt(-1)"),
            ("force_acos_beyond_one", pushed("acos(2)"), "acos(2)"),
            (
                "gathered_product",
                pushed("q1 * 2^1000 * 2^100"),
                "q1 * 2^1000 * 2^100",
            ),
            (
                "frame_divides_by_zero",
                two_link_with("tx(l1)", "tx(1/0)"),
                "1/0",
            ),
            (
                "helper_power",
                welder.replacen("s = \"10*tau^3", "s = \"tau^(2^10000) + 10*tau^3", 1),
                "2^10000",
            ),
            (
                "mass_1e308",
                two_link_with("mass = 1.0", "mass = 1e308"),
                "1e308",
            ),
        ];
        for (name, text, culprit) in cases {
            let file = format!("{name}.toml");
            let rendered = refused(&file, &text);
            // located: file:line:column, with the culprit under the caret's line
            assert!(rendered.contains(&format!("{file}:")), "{rendered}");
            assert!(rendered.contains(culprit), "{rendered}");
            assert!(rendered.contains("help:"), "{rendered}");
            insta::assert_snapshot!(name, rendered);
            // the interpreter and the emitter never see it
            assert!(compile(&file, &text).is_err());
        }
    }

    /// The same shapes at physical sizes compile (what is refused is the overflow).
    #[test]
    fn physical_sizes_compile() {
        for text in [
            pushed("1/2"),
            pushed("sqrt(2) + acos(0.5)"),
            pushed("q1 * 2^500 * 2^100"),
            two_link_with("mass = 1.0", "mass = 1e30"),
        ] {
            if let Err(d) = compile("ok.toml", &text) {
                panic!("{}", d.render());
            }
        }
    }
}

mod huge_names {
    use super::*;

    /// A name of 100 000 characters is cut in every message that echoes it (a duplicate
    /// body, an unused coordinate and the drive block its help suggests), and the
    /// suggestions cost no edit distance on it.
    #[test]
    fn are_cut_in_every_message() {
        let long = "x".repeat(100_000);
        let bodies = two_link_with("name = \"upper\"", &format!("name = \"{long}\""));
        let bodies = bodies.replacen("name = \"fore\"", &format!("name = \"{long}\""), 1);
        let coordinates = two_link_with(
            "coordinates = [\"q1\", \"q2\"]",
            &format!("coordinates = [\"q1\", \"q2\", \"{long}\"]"),
        );
        let started = std::time::Instant::now();
        for (name, text) in [("bodies", bodies), ("coordinates", coordinates)] {
            let rendered = refused(&format!("{name}.toml"), &text);
            // the quoted source line is cut by the renderer; the messages by the names
            assert!(rendered.len() < 3_000, "{name}: {} bytes", rendered.len());
            assert!(
                rendered.contains("(100000 characters)")
                    || rendered.contains("(100002 characters)"),
                "{rendered}"
            );
            insta::assert_snapshot!(format!("huge_name_{name}"), rendered);
        }
        assert!(started.elapsed().as_secs() < 30, "{:?}", started.elapsed());
    }
}

/// A model of 2 000 coordinates (a URDF chain) took over 9 GB in `kidym import` and
/// `kidym check` before it was killed; beyond `MAX_COORDINATES` = 500 it is now a located
/// error, found before the rest of the validation (which alone took 11 s at 2 000).
#[test]
fn too_many_coordinates_are_a_located_error_in_bounded_time() {
    let chain = |n: usize| {
        let mut t = format!(
            "[model]\nname = \"chain\"\ncoordinates = [{}]\n",
            (0..n)
                .map(|i| format!("\"q{i}\""))
                .collect::<Vec<_>>()
                .join(", ")
        );
        for i in 0..n {
            let parent = if i > 0 {
                format!("parent = \"b{}\"\n", i - 1)
            } else {
                String::new()
            };
            t += &format!(
                "[[body]]\nname = \"b{i}\"\n{parent}frame = \"rz(q{i}) tx(0.1)\"\nmass = 1\n"
            );
        }
        t
    };
    let start = std::time::Instant::now();
    let text = refused("chain.toml", &chain(2_000));
    assert!(
        start.elapsed() < std::time::Duration::from_secs(10),
        "{:?}",
        start.elapsed()
    );
    assert!(text.contains("chain.toml:3:15"), "{text}");
    assert!(
        text.contains("the model has 2000 coordinates; kidym compiles at most 500"),
        "{text}"
    );
    assert_eq!(text.matches("error:").count(), 1, "{text}");
    assert_eq!(kidym::compiler::model::MAX_COORDINATES, 500);
}

/// 20 000 bodies with an unknown parent: `kidym check` took 194 s, 8.7 GB and wrote 3 GB
/// of messages (each listed every body and quoted the whole file); now the first 100
/// problems are shown, each listing 32 names, then the count of the rest.
#[test]
fn twenty_thousand_problems_are_summarised_in_bounded_time_and_text() {
    let mut text = String::from(
        "[model]\nname = \"c\"\ncoordinates = [\"q\"]\n[[body]]\nname = \"b\"\nframe = \"rz(q)\"\n",
    );
    for i in 0..20_000 {
        text += &format!("[[body]]\nname = \"x{i}\"\nparent = \"nope\"\nframe = \"\"\n");
    }
    let start = std::time::Instant::now();
    let shown = refused("many.toml", &text);
    assert!(
        start.elapsed() < std::time::Duration::from_secs(30),
        "{:?}",
        start.elapsed()
    );
    assert!(shown.len() < 100_000, "{} bytes", shown.len());
    // 100 problems shown (all but one an unknown parent), and the summary
    assert_eq!(shown.matches("error: ").count(), 101);
    assert!(shown.matches("unknown parent `nope`").count() >= 99);
    assert!(shown.contains("… (20001 in all)"), "the listing is cut");
    assert!(
        shown.contains("… and 19901 more (the first 100 are shown: mend them first)")
            && shown.ends_with("error: 20001 problems in many.toml\n"),
        "{}",
        &shown[shown.len() - 300..]
    );
}
