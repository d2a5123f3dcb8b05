//! Output paths that are an input: `kidym import robot.urdf -o robot.urdf` or
//! `kidym view arm.toml --html arm.toml` overwrote the file they read, without a word.

use crate::Failure;
use std::path::Path;

/// Whether `a` and `b` name the same existing file (the same inode on unix, so a hard link
/// or a `./` prefix counts too).
fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) else {
        return false;
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        ma.dev() == mb.dev() && ma.ino() == mb.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (ma, mb);
        matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
    }
}

/// An error if the output `out` of option `flag` is the input file `input`.
pub fn not_the_input(out: Option<&Path>, flag: &str, input: &Path) -> Result<(), Failure> {
    match out {
        Some(out) if same_file(out, input) => Err(Failure(format!(
            "error: {flag} `{}` is the input file `{}`: writing it would destroy it\n  = help: give {flag} another path",
            out.display(),
            input.display()
        ))),
        _ => Ok(()),
    }
}
