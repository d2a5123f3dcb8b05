//! From spanned TOML strings to spanned expressions and frames.

use super::diagnostic::Diagnostic;
use super::expr::{self, Expr, Parser, Span, SyntaxError};
use toml::Spanned;

/// Where the text of a TOML string value starts in the file, if the value can be quoted
/// byte for byte (no escapes); otherwise `None` and errors point at the whole value.
pub fn content_offset(source: &str, s: &Spanned<String>) -> Option<usize> {
    let span = s.span();
    let raw = source.get(span.clone())?;
    for quote in ["\"\"\"", "'''", "\"", "'"] {
        if raw.starts_with(quote) && raw.ends_with(quote) && raw.len() >= 2 * quote.len() {
            let inner = &raw[quote.len()..raw.len() - quote.len()];
            if inner == s.get_ref() {
                return Some(span.start + quote.len());
            }
            // A multi-line string drops one newline right after the opening quotes.
            if quote.len() == 3 && inner.strip_prefix('\n') == Some(s.get_ref().as_str()) {
                return Some(span.start + 4);
            }
        }
    }
    None
}

/// Moves a span inside the string to the file, or falls back to the whole value.
pub fn file_span(offset: Option<usize>, whole: &Span, inner: &Span) -> Span {
    match offset {
        Some(o) => o + inner.start..o + inner.end,
        None => whole.clone(),
    }
}

/// Turns a syntax error inside a string into a diagnostic about the file.
pub fn syntax_diagnostic(e: SyntaxError, offset: Option<usize>, whole: &Span) -> Diagnostic {
    let d = Diagnostic::new(
        format!("syntax error in expression: {}", e.message),
        file_span(offset, whole, &e.span),
    );
    match e.help {
        Some(h) => d.help(h),
        None => d.help("expressions use numbers, names, + - * / ^, parentheses and functions such as sin(x), atan2(y, x), deg(x)"),
    }
}

/// Parses a string value as an expression with spans in file bytes.
pub fn parse_expr(source: &str, s: &Spanned<String>) -> Result<Expr, Diagnostic> {
    let offset = content_offset(source, s);
    let whole = s.span();
    match expr::parse(s.get_ref()) {
        Ok(mut e) => {
            match offset {
                Some(o) => e.shift(o),
                None => set_span(&mut e, &whole),
            }
            Ok(e)
        }
        Err(err) => Err(syntax_diagnostic(err, offset, &whole)),
    }
}

fn set_span(e: &mut Expr, span: &Span) {
    e.span = span.clone();
    match &mut e.kind {
        expr::ExprKind::Num(_) | expr::ExprKind::Name(_) => {}
        expr::ExprKind::Neg(a) => set_span(a, span),
        expr::ExprKind::Binary(_, a, b) => {
            set_span(a, span);
            set_span(b, span);
        }
        expr::ExprKind::Call(_, args) => args.iter_mut().for_each(|a| set_span(a, span)),
    }
}

/// One elementary transform as written: its name, the name's span, its arguments.
pub struct RawStep {
    /// `tx`, `rz`, `ra`, ...
    pub name: String,
    /// Span of the whole `rz(...)` in the file.
    pub span: Span,
    /// Span of the name in the file.
    pub name_span: Span,
    /// The arguments.
    pub args: Vec<Expr>,
}

/// Parses a frame string: elementary transforms separated by white space.
pub fn parse_frame(source: &str, s: &Spanned<String>) -> Result<Vec<RawStep>, Diagnostic> {
    let offset = content_offset(source, s);
    let whole = s.span();
    let text = s.get_ref();
    let mut p = Parser::new(text);
    let mut steps = Vec::new();
    let fail = |e: SyntaxError| syntax_diagnostic(e, offset, &whole);
    loop {
        p.skip_ws();
        let start = p.pos;
        match p.peek() {
            None => break,
            Some(c) if c.is_alphabetic() => {}
            Some(_) => {
                return Err(fail(SyntaxError {
                    message: "expected an elementary transform such as `rz(q1)` or `tx(0.5)`"
                        .into(),
                    span: p.error_here("").span,
                    help: Some(STEP_HELP.into()),
                }));
            }
        }
        let name = p.ident();
        let name_span = start..p.pos;
        p.expect('(', &format!("`(` after `{name}`")).map_err(|e| {
            fail(SyntaxError {
                help: Some(STEP_HELP.into()),
                ..e
            })
        })?;
        let mut args = vec![p.expr().map_err(fail)?];
        loop {
            p.skip_ws();
            if p.peek() == Some(',') {
                p.pos += 1;
                args.push(p.expr().map_err(fail)?);
            } else {
                break;
            }
        }
        p.expect(')', &format!("`)` to close `{name}(`"))
            .map_err(|e| {
                fail(SyntaxError {
                    help: Some(format!("close each transform's argument list: {name}(...)")),
                    ..e
                })
            })?;
        let span = start..p.pos;
        for a in &mut args {
            match offset {
                Some(o) => a.shift(o),
                None => set_span(a, &whole),
            }
        }
        steps.push(RawStep {
            name,
            span: file_span(offset, &whole, &span),
            name_span: file_span(offset, &whole, &name_span),
            args,
        });
    }
    Ok(steps)
}

/// What the frame syntax accepts, for help texts.
pub const STEP_HELP: &str = "a frame is a sequence of tx(d) ty(d) tz(d) (shifts), rx(a) ry(a) rz(a) (rotations), ta(x, y, z, d) and ra(x, y, z, a) (along or about the axis (x, y, z)), separated by spaces";
