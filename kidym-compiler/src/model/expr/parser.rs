//! The recursive-descent parser of the expression language (its grammar is in the module's
//! documentation, [`super`]).

use super::{
    BinOp, Expr, ExprKind, Function, MAX_DEPTH, MAX_TREE_DEPTH, Span, Symbol, SyntaxError,
};

/// A recursive-descent parser over the bytes of one string.
pub(crate) struct Parser<'a> {
    pub(crate) text: &'a str,
    pub(crate) pos: usize,
    /// Nesting levels (parentheses, signs, powers) around the current position.
    depth: usize,
    /// Tree levels around the current position: the nesting plus the operators of every
    /// enclosing chain so far.
    tree_depth: usize,
}

impl<'a> Parser<'a> {
    pub(crate) fn new(text: &'a str) -> Self {
        Parser {
            text,
            pos: 0,
            depth: 0,
            tree_depth: 0,
        }
    }

    pub(crate) fn skip_ws(&mut self) {
        while let Some(c) = self.peek() {
            if c.is_whitespace() {
                self.pos += c.len_utf8();
            } else {
                break;
            }
        }
    }

    pub(crate) fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn eat(&mut self, c: char) -> bool {
        self.skip_ws();
        if self.peek() == Some(c) {
            self.pos += c.len_utf8();
            true
        } else {
            false
        }
    }

    pub(crate) fn error_here(&self, message: &str) -> SyntaxError {
        let end = self.peek().map_or(self.pos, |c| self.pos + c.len_utf8());
        SyntaxError {
            message: message.to_string(),
            span: self.pos..end,
            help: None,
        }
    }

    pub(crate) fn expect(&mut self, c: char, what: &str) -> Result<(), SyntaxError> {
        if self.eat(c) {
            Ok(())
        } else {
            Err(self.error_here(&format!("expected {what}, found {}", self.found())))
        }
    }

    /// What is at the current position, for messages: `` `x` `` or "the end".
    pub(crate) fn found(&self) -> String {
        match self.peek() {
            Some(c) => format!("`{c}`"),
            None => "the end".to_string(),
        }
    }

    pub(crate) fn expr(&mut self) -> Result<Expr, SyntaxError> {
        let outer = self.tree_depth;
        let e = self.chain(Self::term, |p| {
            if p.eat('+') {
                Some(BinOp::Add)
            } else if p.eat('-') {
                Some(BinOp::Sub)
            } else {
                None
            }
        });
        self.tree_depth = outer;
        e
    }

    fn term(&mut self) -> Result<Expr, SyntaxError> {
        let outer = self.tree_depth;
        let e = self.chain(Self::unary, |p| {
            if p.eat('*') {
                Some(BinOp::Mul)
            } else if p.eat('/') {
                Some(BinOp::Div)
            } else {
                None
            }
        });
        self.tree_depth = outer;
        e
    }

    /// `operand (op operand)*`, left-associated; each operator adds a level to the tree
    /// (the caller restores [`Parser::tree_depth`]).
    fn chain(
        &mut self,
        operand: fn(&mut Self) -> Result<Expr, SyntaxError>,
        op: fn(&mut Self) -> Option<BinOp>,
    ) -> Result<Expr, SyntaxError> {
        let mut lhs = operand(self)?;
        while let Some(op) = op(self) {
            self.tree_depth += 1;
            let rhs = operand(self)?;
            lhs = binary(op, lhs, rhs);
        }
        Ok(lhs)
    }

    fn unary(&mut self) -> Result<Expr, SyntaxError> {
        self.skip_ws();
        if self.depth >= MAX_DEPTH {
            return Err(SyntaxError {
                help: Some("split the expression into parameters".into()),
                ..self.error_here(&format!(
                    "expression nested more than {MAX_DEPTH} levels deep"
                ))
            });
        }
        if self.tree_depth >= MAX_TREE_DEPTH {
            return Err(SyntaxError {
                help: Some(format!(
                    "an expression may be at most {MAX_TREE_DEPTH} operations deep (each `+ - * /` of a chain counts, as does each nesting level): split it into parameters, or into `let` helpers in a motion"
                )),
                ..self.error_here(&format!(
                    "expression more than {MAX_TREE_DEPTH} operations deep"
                ))
            });
        }
        self.depth += 1;
        self.tree_depth += 1;
        let e = self.unary_inner();
        self.depth -= 1;
        self.tree_depth -= 1;
        e
    }

    fn unary_inner(&mut self) -> Result<Expr, SyntaxError> {
        let start = self.pos;
        if self.eat('-') {
            let e = self.unary()?;
            let span = start..e.span.end;
            return Ok(Expr {
                kind: ExprKind::Neg(Box::new(e)),
                span,
            });
        }
        if self.eat('+') {
            return self.unary();
        }
        let base = self.atom()?;
        if self.eat('^') {
            let exp = self.unary()?;
            return Ok(binary(BinOp::Pow, base, exp));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Expr, SyntaxError> {
        self.skip_ws();
        let start = self.pos;
        match self.peek() {
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(),
            Some(c) if c.is_alphabetic() || c == '_' => {
                let name = self.ident();
                let name_span = start..self.pos;
                self.skip_ws();
                if self.peek() == Some('(') {
                    self.call(name, name_span)
                } else {
                    Ok(Expr {
                        kind: ExprKind::Name(Symbol::Unresolved(name)),
                        span: name_span,
                    })
                }
            }
            Some('(') => {
                self.pos += 1;
                let mut e = self.expr()?;
                self.expect(')', "`)` to close the parenthesis")
                    .map_err(|e| SyntaxError {
                        help: Some("add the missing `)`".into()),
                        ..e
                    })?;
                e.span = start..self.pos;
                Ok(e)
            }
            Some(_) | None => Err(self.error_here(&format!(
                "expected a number, a name or `(`, found {}",
                self.found()
            ))),
        }
    }

    pub(crate) fn ident(&mut self) -> String {
        let start = self.pos;
        while let Some(c) = self.peek() {
            if c.is_alphanumeric() || c == '_' {
                self.pos += c.len_utf8();
            } else {
                break;
            }
        }
        self.text[start..self.pos].to_string()
    }

    fn number(&mut self) -> Result<Expr, SyntaxError> {
        let start = self.pos;
        let bytes = self.text.as_bytes();
        let mut end = start;
        while end < bytes.len() && (bytes[end].is_ascii_digit() || bytes[end] == b'.') {
            end += 1;
        }
        if end < bytes.len() && (bytes[end] == b'e' || bytes[end] == b'E') {
            let mut k = end + 1;
            if k < bytes.len() && (bytes[k] == b'+' || bytes[k] == b'-') {
                k += 1;
            }
            if k < bytes.len() && bytes[k].is_ascii_digit() {
                while k < bytes.len() && bytes[k].is_ascii_digit() {
                    k += 1;
                }
                end = k;
            }
        }
        self.pos = end;
        let text = &self.text[start..end];
        if let Some(e) = self.unit_after(start, text) {
            return Err(e);
        }
        match text.parse::<f64>() {
            Ok(v) => Ok(Expr {
                kind: ExprKind::Num(v),
                span: start..end,
            }),
            Err(_) => Err(SyntaxError {
                message: format!("`{text}` is not a number"),
                span: start..end,
                help: Some("write numbers as 12, 0.5, 1.5e-3".into()),
            }),
        }
    }

    /// A number with a unit or a name glued to it (`90deg`, `90 deg`, `90°`, `2pi`): an
    /// error that says how to write it, instead of a bare syntax error further on.
    fn unit_after(&self, start: usize, number: &str) -> Option<SyntaxError> {
        let rest = &self.text[self.pos..];
        let spaced = rest.trim_start();
        let word: String = spaced
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '°')
            .collect();
        let glued = rest.len() == spaced.len();
        let end = self.pos + (rest.len() - spaced.len()) + word.len();
        let written = &self.text[start..end];
        let is_degrees = matches!(word.as_str(), "deg" | "degree" | "degrees" | "°");
        let help = if is_degrees {
            format!("angles are in radians: write deg({number}) for {number} degrees")
        } else if matches!(word.as_str(), "rad" | "rads" | "radian" | "radians") {
            format!("angles are in radians already: write {number}")
        } else if glued && !word.is_empty() {
            format!("multiplication is written out: {number}*{word}")
        } else {
            return None;
        };
        Some(SyntaxError {
            message: format!("`{written}`: a number cannot carry a unit or a name"),
            span: start..end,
            help: Some(help),
        })
    }

    fn call(&mut self, name: String, name_span: Span) -> Result<Expr, SyntaxError> {
        let Some(f) = Function::by_name(&name) else {
            let known: Vec<&str> = Function::ALL.iter().map(|(n, _)| *n).collect();
            let list = known.join(", ");
            // MATLAB's sind, cosd, tand, ...: degrees go through deg().
            let degrees = name
                .strip_suffix('d')
                .filter(|f| ["sin", "cos", "tan"].contains(f));
            let help = match (
                degrees,
                crate::model::suggest::closest(&name, known.iter().copied()),
            ) {
                (Some(f), _) => {
                    format!("angles are in radians: write {f}(deg(x)) for x in degrees")
                }
                (None, Some(c)) => format!("did you mean `{c}`? the functions are: {list}"),
                (None, None) => format!("the functions are: {list}"),
            };
            return Err(SyntaxError {
                message: format!("unknown function `{}`", crate::model::suggest::shown(&name)),
                span: name_span,
                help: Some(help),
            });
        };
        self.expect('(', "`(`")?;
        let mut args = vec![self.expr()?];
        while self.eat(',') {
            args.push(self.expr()?);
        }
        self.expect(')', &format!("`,` or `)` to close `{name}(`"))?;
        let span = name_span.start..self.pos;
        if args.len() != f.arity() {
            let s = if f.arity() == 1 { "" } else { "s" };
            let usage = if f == Function::Atan2 {
                "atan2(y, x)".to_string()
            } else {
                format!("{name}(x)")
            };
            return Err(SyntaxError {
                message: format!(
                    "`{name}` takes {} argument{s}, found {}",
                    f.arity(),
                    args.len()
                ),
                span,
                help: Some(format!("write {usage}")),
            });
        }
        Ok(Expr {
            kind: ExprKind::Call(f, args),
            span,
        })
    }
}

fn binary(op: BinOp, lhs: Expr, rhs: Expr) -> Expr {
    let span = lhs.span.start..rhs.span.end;
    Expr {
        kind: ExprKind::Binary(op, Box::new(lhs), Box::new(rhs)),
        span,
    }
}
