//! Errors that quote the model file.
//!
//! Every problem with a model is a [`Diagnostic`]: a message, the byte span it is about, a
//! label for the caret line and a hint at what would be right. [`Diagnostics::render`] turns
//! them into the text that both the CLI and the macro's `compile_error!` show:
//!
//! ```text
//! error: unknown parent `link9`
//!   --> models/arm.toml:12:10
//!    |
//! 12 | parent = "link9"
//!    |          ^^^^^^^ no body is named `link9`
//!    |
//!    = help: the parent is `base` or one of the bodies: link1, link2
//! ```

use annotate_snippets::{AnnotationKind, Group, Level, Renderer, Snippet};
use std::fmt;
use std::ops::Range;

/// One problem in a model file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// What is wrong.
    pub message: String,
    /// The bytes of the file it is about (`None` if it is about the file as a whole).
    pub span: Option<Range<usize>>,
    /// A short note under the caret.
    pub label: String,
    /// What would be right.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic about `span`.
    pub fn new(message: impl Into<String>, span: Range<usize>) -> Self {
        Diagnostic {
            message: message.into(),
            span: Some(span),
            label: String::new(),
            help: None,
        }
    }

    /// A diagnostic about the whole file.
    pub fn whole_file(message: impl Into<String>) -> Self {
        Diagnostic {
            message: message.into(),
            span: None,
            label: String::new(),
            help: None,
        }
    }

    /// Sets the label under the caret.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// Sets the hint at what would be right.
    pub fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }
}

/// The problems found in one model file, with the file's name and text to quote from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostics {
    /// The file name as the user gave it.
    pub file: String,
    /// The file's text.
    pub source: String,
    /// The problems, in the order they were found.
    pub list: Vec<Diagnostic>,
}

/// The most problems a rendering shows; the count of the rest follows.
pub const MAX_RENDERED: usize = 100;

impl Diagnostics {
    /// Diagnostics for `file` with text `source`.
    pub fn new(file: &str, source: &str, list: Vec<Diagnostic>) -> Self {
        Diagnostics {
            file: file.to_string(),
            source: source.to_string(),
            list,
        }
    }

    /// Line and column (both from 1, columns in characters) of a byte offset.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        line_col(&self.source, offset)
    }

    /// The rendered text of every diagnostic, rustc style, without colour.
    pub fn render(&self) -> String {
        self.render_as(Level::ERROR, true)
    }

    /// The same for warnings (`warning: …`): problems that do not stop compilation, such
    /// as [`Model::warnings`](super::Model::warnings).
    pub fn render_warnings(&self) -> String {
        if self.list.is_empty() {
            return String::new();
        }
        self.render_as(Level::WARNING, false)
    }

    fn render_as(&self, level: Level<'_>, summary: bool) -> String {
        let renderer = Renderer::plain();
        let mut out = String::new();
        // each problem quotes the file: 20 000 of them took minutes and gigabytes
        for d in self.list.iter().take(MAX_RENDERED) {
            let message = cut_long_words(&d.message);
            let label = cut_long_words(&d.label);
            let help = d.help.as_deref().map(cut_long_words);
            let title = Group::with_title(level.clone().primary_title(message.as_ref()));
            let group = match &d.span {
                Some(span) => {
                    let span = clamp(span.clone(), &self.source);
                    let label = (!label.is_empty()).then_some(label.as_ref());
                    title.element(
                        Snippet::source(self.source.as_str())
                            .path(self.file.as_str())
                            .annotation(AnnotationKind::Primary.span(span).label(label)),
                    )
                }
                None => title.element(Level::NOTE.message(format!("in {}", self.file))),
            };
            let group = match &help {
                Some(h) => group.element(Level::HELP.message(h.as_ref())),
                None => group,
            };
            out.push_str(&renderer.render(&[group]));
            out.push_str("\n\n");
        }
        if self.list.len() > MAX_RENDERED {
            out.push_str(&format!(
                "… and {} more (the first {MAX_RENDERED} are shown: mend them first)\n\n",
                self.list.len() - MAX_RENDERED
            ));
        }
        if self.list.len() > 1 && summary {
            out.push_str(&format!(
                "error: {} problems in {}\n",
                self.list.len(),
                self.file
            ));
        }
        out.trim_end().to_string() + "\n"
    }
}

/// One problem as a list of them, so that `?` passes a single diagnostic on where every
/// problem is collected.
impl From<Diagnostic> for Vec<Diagnostic> {
    fn from(d: Diagnostic) -> Self {
        vec![d]
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render())
    }
}

impl std::error::Error for Diagnostics {}

/// A word (a run without white space) longer than this in a message is cut.
const LONGEST_WORD: usize = 100;

/// `text` with every word longer than [`LONGEST_WORD`] characters cut like
/// [`super::suggest::shown`]: a huge name echoed by any message (`two bodies are named
/// `…``, a suggested `[[element]]` block) stays a line, not 100 KB of terminal.
fn cut_long_words(text: &str) -> std::borrow::Cow<'_, str> {
    let long = |w: &str| w.chars().count() > LONGEST_WORD;
    if !text.split(char::is_whitespace).any(long) {
        return std::borrow::Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(LONGEST_WORD * 4);
    let mut word = String::new();
    let flush = |word: &mut String, out: &mut String| {
        if long(word) {
            out.push_str(&super::suggest::shown(word));
        } else {
            out.push_str(word);
        }
        word.clear();
    };
    for c in text.chars() {
        if c.is_whitespace() {
            flush(&mut word, &mut out);
            out.push(c);
        } else {
            word.push(c);
        }
    }
    flush(&mut word, &mut out);
    std::borrow::Cow::Owned(out)
}

/// Line and column (both from 1; the column counts characters) of byte `offset` in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..floor_char(text, offset)];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

fn floor_char(text: &str, mut i: usize) -> usize {
    while i > 0 && !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Keeps a span inside the text and on character boundaries.
fn clamp(span: Range<usize>, text: &str) -> Range<usize> {
    let start = floor_char(text, span.start.min(text.len()));
    let end = floor_char(text, span.end.min(text.len())).max(start);
    start..end
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_file_line_column_and_caret() {
        let src = "[model]\nname = \"x\"\nparent = \"link9\"\n";
        let start = src.find("\"link9\"").unwrap();
        let d = Diagnostic::new("unknown parent `link9`", start..start + 7)
            .label("no body is named `link9`")
            .help("the parent is `base` or one of the bodies");
        let text = Diagnostics::new("models/arm.toml", src, vec![d]).render();
        assert!(text.contains("models/arm.toml:3:10"), "{text}");
        assert!(text.contains("^^^^^^^"), "{text}");
        assert!(text.contains("help: the parent is"), "{text}");
    }

    #[test]
    fn line_col_counts_characters() {
        assert_eq!(line_col("ab\ncé d", 7), (2, 4));
        assert_eq!(line_col("x", 0), (1, 1));
    }
}
