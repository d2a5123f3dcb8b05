//! The problems of one URDF file, rendered like a model file's: file:line:column, the line,
//! a caret, a help.

use crate::model::Diagnostic;

/// Every problem found so far, in the order found.
pub type Problems = Vec<Diagnostic>;

/// The byte offset of 1-based `row` and `col` (in characters), as roxmltree reports them.
pub fn at_pos(source: &str, row: usize, col: usize) -> usize {
    let mut offset = 0;
    for (i, line) in source.split_inclusive('\n').enumerate() {
        if i + 1 == row {
            let within = line
                .char_indices()
                .nth(col.saturating_sub(1))
                .map_or(line.len(), |(b, _)| b);
            return (offset + within).min(source.len());
        }
        offset += line.len();
    }
    source.len()
}

/// The diagnostic of a text roxmltree refuses. The errors it places at 1:1 for want of a
/// position are placed where they are: a file cut short at its end, a DTD at `<!DOCTYPE`.
pub fn not_xml(source: &str, e: &roxmltree::Error) -> Diagnostic {
    use roxmltree::Error as E;
    let end = source.trim_end().len().saturating_sub(1);
    let (at, label, help) = match e {
        E::UnexpectedEndOfStream | E::UnclosedRootNode => (
            end,
            "the file ends here",
            "the file ends before its XML is complete: is it cut short? every element opened must be closed, the last with </robot>",
        ),
        E::DtdDetected => (
            source.find("<!DOCTYPE").unwrap_or(0),
            "a DTD",
            "a <!DOCTYPE …> block (its entities could expand without bound) is not read: remove it; a URDF needs none",
        ),
        E::NoRootNode => (
            0,
            "no element",
            "a URDF is an XML document with one root element: <robot name=\"…\"> … </robot>",
        ),
        _ => {
            let pos = e.pos();
            (
                at_pos(source, pos.row as usize, pos.col as usize),
                "here",
                "a URDF is an XML document: check the tags and quotes around this place",
            )
        }
    };
    let at = at.min(source.len());
    let width = source[at..].chars().next().map_or(0, char::len_utf8);
    Diagnostic::new(format!("this is not well-formed XML: {e}"), at..at + width)
        .label(label)
        .help(help)
}

#[cfg(test)]
mod tests {
    use super::at_pos;

    #[test]
    fn rows_and_columns_are_from_one() {
        let s = "ab\ncé d\n";
        assert_eq!(at_pos(s, 1, 1), 0);
        // `é` is two bytes
        assert_eq!(at_pos(s, 2, 3), 6);
        assert_eq!(at_pos(s, 9, 1), s.len());
    }
}
