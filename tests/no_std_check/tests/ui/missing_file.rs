// A model file that does not exist: a compiler error naming the path, not a panic.
kidym::model!("models/no_such_model.toml");

fn main() {}
