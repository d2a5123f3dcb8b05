//! Messages for a name given on the command line that the model or the program does not know
//! (`--motion`, `--configurations`, `--criterion`, `--body`): the name cut to a readable
//! length, a "did you mean" when one is close (the compiler's own rule), and the list.

use kidym::compiler::model::suggest;

/// `error: {what} `{name}`` with its help: did you mean the closest of `known`, and what
/// they all are (`kind`: "motions").
pub fn message(what: &str, name: &str, kind: &str, known: &[&str]) -> String {
    let list = if known.is_empty() {
        "(none)".to_string()
    } else {
        suggest::listing(known)
    };
    let closest = suggest::closest(name, known.iter().copied())
        .map(|c| format!("did you mean `{}`? ", suggest::shown(c)))
        .unwrap_or_default();
    format!(
        "error: {what} `{}`\n  = help: {closest}the {kind} are: {list}",
        suggest::shown(name)
    )
}
