// Several independent mistakes in one model: the macro reports all of them at once.
kidym::model!("tests/malformed/several_errors.toml");

fn main() {}
