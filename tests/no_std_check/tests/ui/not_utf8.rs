// A model file that is not UTF-8 (a Latin-1 é): the byte's line and column, and how to fix it.
kidym::model!("tests/no_std_check/tests/ui/latin1.toml");

fn main() {}
