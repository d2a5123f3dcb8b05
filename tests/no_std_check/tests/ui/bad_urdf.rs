// A model whose `[model] urdf` is bad: the error names the URDF's file, line and column.
kidym::model!("tests/no_std_check/tests/ui/bad_urdf.toml");

fn main() {}
