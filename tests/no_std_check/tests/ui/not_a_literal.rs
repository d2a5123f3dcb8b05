// The macro takes a string literal: anything else is an error at the argument.
kidym::model!(models / puma560);

fn main() {}
