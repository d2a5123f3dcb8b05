//! The reports, the names the comparison carries, and the two back ends agreeing bit for bit.

use super::*;

#[test]
fn generated_and_interpreted_models_give_the_same_comparison_bit_for_bit() {
    let interpreted = interpret(&welder_text());
    let options = Options {
        keep_samples: true,
        samples: 401,
        label: Some("tour".into()),
        ..Options::default()
    };
    let a = compare(&welder::Model, &tour(), &options);
    let b = compare(&interpreted, &tour(), &options);
    assert_eq!(a, b);
    assert_eq!(report::json(&a), report::json(&b));
    assert_eq!(report::table(&a), report::table(&b));
    for (x, y) in a.configurations.iter().zip(&b.configurations) {
        let (x, y) = (x.samples.as_ref().unwrap(), y.samples.as_ref().unwrap());
        for (u, v) in [
            (&x.q, &y.q),
            (&x.qd, &y.qd),
            (&x.qdd, &y.qdd),
            (&x.drive, &y.drive),
        ] {
            assert!(
                u.iter()
                    .zip(v.iter())
                    .all(|(p, q)| p.to_bits() == q.to_bits())
            );
        }
    }
}

#[test]
fn reports_table_json_and_csv() {
    let options = Options {
        keep_samples: true,
        samples: 101,
        label: Some("tour".into()),
        configurations: Some(vec![1, 0, 5]),
        ..Options::default()
    };
    let c = compare(&welder::Model, &tour(), &options);
    let table = report::table(&c);
    eprintln!("{table}");
    let lines: Vec<&str> = table.lines().collect();
    assert!(lines[0].starts_with("Model welder, motion tour: T = 2 s, 101 samples"));
    let header: Vec<&str> = lines[2].split_whitespace().collect();
    assert_eq!(header, ["work,", "J", "lower", "upper", "back_lower"]);
    assert!(lines[3].starts_with("M1 ") && lines[9].starts_with("total "));
    for label in [
        "energy drawn, J",
        "absolute energy, J",
        "peak |M|, N·m",
        "Π at end, J",
    ] {
        assert!(table.contains(label), "{label}");
    }
    assert!(table.contains("Criterion: least |total work| of the drives, J (the paper's)"));
    // JSON: full precision, names as keys
    let text = report::json(&c);
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(json["motion"], "tour");
    assert_eq!(json["samples"], 101);
    assert_eq!(json["criterion"], "total-work");
    // the text of each configuration's `potential_end`, in order
    let potential_end: Vec<&str> = text
        .match_indices("\"potential_end\": ")
        .map(|(at, key)| {
            let rest = &text[at + key.len()..];
            &rest[..rest.find(',').unwrap()]
        })
        .collect();
    assert_eq!(potential_end.len(), c.configurations.len());
    for ((j, k), num) in json["configurations"]
        .as_array()
        .unwrap()
        .iter()
        .zip(&c.configurations)
        .zip(potential_end)
    {
        let m = k.measures.as_ref().unwrap();
        assert_eq!(j["name"], k.name.as_str());
        assert!(close(&j["total_work"], m.total_work));
        assert!(close(&j["work"]["M3"], m.work[2]));
        assert!(close(&j["peak_rate"]["q6"], m.peak_rate[5]));
        assert!(close(&j["potential_end"], m.potential_end));
        // full precision: the text reads back to the same f64 (serde_json's default parser
        // may miss by an ulp; Rust's `str::parse` does not), and it is the shortest such
        // text: the significant digits of Rust's shortest round-trip form
        assert_eq!(
            num.parse::<f64>().unwrap().to_bits(),
            m.potential_end.to_bits()
        );
        assert_eq!(
            significant_digits(num),
            significant_digits(&format!("{:?}", m.potential_end))
        );
        assert!(j["electrical"].is_null() && j["reason"].is_null());
    }
    let selected = json["selected"].as_str().unwrap();
    assert_eq!(Some(selected), c.selected().map(|k| k.name.as_str()));
    // CSV: one file per configuration, the last line's cumulative work is the total work
    let dir = std::env::temp_dir().join(format!("kidym-compare-{}", std::process::id()));
    report::write_csv(&c, &dir).unwrap();
    for k in &c.configurations {
        let text = std::fs::read_to_string(dir.join(format!("{}.csv", k.name))).unwrap();
        let mut rows = text.lines();
        let head: Vec<&str> = rows.next().unwrap().split(',').collect();
        assert_eq!(&head[..3], ["t", "q1", "q2"]);
        assert!(head.contains(&"q6_a") && head.contains(&"M6_power"));
        assert_eq!(head.last(), Some(&"total_work"));
        let rows: Vec<Vec<f64>> = rows
            .map(|r| r.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), 101);
        let m = k.measures.as_ref().unwrap();
        let last = rows.last().unwrap();
        assert_eq!(last[0], 2.0);
        let total = *last.last().unwrap();
        assert!(
            (total - m.total_work).abs() < 1e-12 * m.energy_absolute,
            "{total} vs {}",
            m.total_work
        );
        let w3 = head.iter().position(|h| *h == "M3_work").unwrap();
        assert!((last[w3] - m.work[2]).abs() < 1e-12 * m.energy_absolute);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The significant digits of a decimal number's text: no sign, point, exponent, or leading
/// and trailing zeros.
fn significant_digits(num: &str) -> String {
    let mantissa = num.split(['e', 'E']).next().unwrap_or(num);
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    digits.trim_matches('0').to_string()
}

#[test]
fn model_trait_names_are_carried() {
    let c = compare(
        &welder::Model,
        &tour(),
        &Options {
            samples: 11,
            ..Options::default()
        },
    );
    assert_eq!(c.model, welder::Model.name());
    assert_eq!(c.coordinates, welder::COORDINATES);
    assert_eq!(c.drives, welder::DRIVES);
    assert_eq!(c.configuration_names, welder::CONFIGURATIONS);
    assert_eq!(c.samples, 11);
    // an even number of samples is rounded up
    let c = compare(
        &welder::Model,
        &tour(),
        &Options {
            samples: 10,
            ..Options::default()
        },
    );
    assert_eq!(c.samples, 11);
}
