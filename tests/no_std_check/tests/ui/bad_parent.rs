// A model with an unknown parent: the macro's error quotes the model file with its line and
// column (the same text `kidym check` prints), at the macro call.
kidym::model!("tests/malformed/unknown_parent.toml");

fn main() {}
