//! The paper's welding experiment through the generated code: the welder model compiled by
//! `kidym::model!`, its `spiral` motion carried out in every configuration side by side,
//! and the table of the paper's Table 1 printed — the same numbers as
//! `kidym run models/welder.toml --motion spiral` (which interprets the same model).
//!
//! `cargo run --release --example welder_spiral`

use kidym::compare::{Options, compare, report};

kidym::model!("models/welder.toml");

/// The comparison's table, as `kidym run` prints it.
pub fn table() -> String {
    let motion = welder::motion("spiral").expect("the welder model has the spiral motion");
    let options = Options {
        label: Some("spiral".into()),
        ..Options::default()
    };
    report::table(&compare(&welder::Model, &motion, &options))
}

fn main() {
    print!("{}", table());
}
