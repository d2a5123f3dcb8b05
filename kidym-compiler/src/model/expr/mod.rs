//! The expression language inside model strings: `"a2 * cos(q2 - pi/2) + deg(15)"`.
//!
//! Grammar (usual precedence, `^` binds tighter than unary minus and associates right):
//! ```text
//! expr    := term (('+' | '-') term)*
//! term    := unary (('*' | '/') unary)*
//! unary   := '-' unary | '+' unary | power
//! power   := atom ('^' unary)?
//! atom    := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
//! ```
//! Names are resolved later ([`Expr::resolve`]) against parameters, coordinates, `t` and
//! `pi`; parsing only builds the tree, with byte spans relative to the string.

use std::ops::Range;

/// A byte range inside the expression's text.
pub type Span = Range<usize>;

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
}

/// The functions of the expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    /// `sin(x)`
    Sin,
    /// `cos(x)`
    Cos,
    /// `tan(x)`
    Tan,
    /// `asin(x)`
    Asin,
    /// `acos(x)`
    Acos,
    /// `atan(x)`
    Atan,
    /// `atan2(y, x)`
    Atan2,
    /// `sqrt(x)`
    Sqrt,
    /// `exp(x)`
    Exp,
    /// `ln(x)`
    Ln,
    /// `abs(x)`
    Abs,
    /// `deg(x)`: x degrees in radians.
    Deg,
}

impl Function {
    /// Every function with its name, for lookups and for "did you mean" lists.
    pub const ALL: [(&'static str, Function); 12] = [
        ("sin", Function::Sin),
        ("cos", Function::Cos),
        ("tan", Function::Tan),
        ("asin", Function::Asin),
        ("acos", Function::Acos),
        ("atan", Function::Atan),
        ("atan2", Function::Atan2),
        ("sqrt", Function::Sqrt),
        ("exp", Function::Exp),
        ("ln", Function::Ln),
        ("abs", Function::Abs),
        ("deg", Function::Deg),
    ];

    /// Looks a function up by name.
    pub fn by_name(name: &str) -> Option<Function> {
        Self::ALL.iter().find(|(n, _)| *n == name).map(|&(_, f)| f)
    }

    /// How many arguments the function takes.
    pub fn arity(self) -> usize {
        if self == Function::Atan2 { 2 } else { 1 }
    }
}

/// What a name in an expression stands for, once resolved.
#[derive(Clone, Debug, PartialEq)]
pub enum Symbol {
    /// Not resolved yet (as parsed).
    Unresolved(String),
    /// A constant (a parameter's value or `pi`).
    Const(f64),
    /// Coordinate number `i` of the model.
    Coordinate(usize),
    /// Time `t`.
    Time,
    /// Motion helper (`let`) number `i` of its motion ([`crate::model::Motion::helpers`]):
    /// a reference, not a copy, so that helpers built on helpers stay as large as the file
    /// (each is evaluated, and becomes a node of the graph, once).
    Helper(usize),
}

/// An expression tree node with its span.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// What the node is.
    pub kind: ExprKind,
    /// Where it is, in bytes of the expression text (or of the file, once shifted).
    pub span: Span,
}

/// The kinds of expression nodes.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// A number literal.
    Num(f64),
    /// A name.
    Name(Symbol),
    /// `-x`.
    Neg(Box<Expr>),
    /// `a op b`.
    Binary(BinOp, Box<Expr>, Box<Expr>),
    /// `f(args)`.
    Call(Function, Vec<Expr>),
}

/// A syntax error: what was expected, where.
#[derive(Clone, Debug, PartialEq)]
pub struct SyntaxError {
    /// What is wrong, e.g. "expected `)`".
    pub message: String,
    /// Where.
    pub span: Span,
    /// What would be right.
    pub help: Option<String>,
}

/// Parses a whole string as one expression.
///
/// ```
/// use kidym_compiler::model::expr::{parse, ExprKind, BinOp};
/// let e = parse("1 + 2 * x").unwrap();
/// assert!(matches!(e.kind, ExprKind::Binary(BinOp::Add, _, _)));
/// assert!(parse("1 +").is_err());
/// ```
pub fn parse(text: &str) -> Result<Expr, SyntaxError> {
    let mut p = Parser::new(text);
    let e = p.expr()?;
    p.skip_ws();
    if p.pos < text.len() {
        return Err(p.error_here(&format!(
            "expected an operator or the end of the expression, found {}",
            p.found()
        )));
    }
    Ok(e)
}

/// How deeply expressions may nest (parentheses, signs, powers): deeper input is rejected
/// rather than risking the stack.
pub const MAX_DEPTH: usize = 200;

/// How deep an expression's tree may be, counting each operator of a chain (`a + b + c`
/// is two levels: the parser builds it left-associated) as well as the nesting. Every
/// later pass (resolution, evaluation, the graph) walks the tree recursively, so its depth
/// is what must stay bounded for the stack. 500 leaves room for the long sums and products
/// a person writes, is far below what overflows a thread's stack in a debug build (about
/// 50 000 levels on the CLI's 8 MB main thread), and keeps the code the macro emits for one
/// such chain (three `let`s a term for `sin(k*t)`) well below the ~2 500 `let`s of one
/// function at which rustc's debug-info emission overflows its own stack (rustc 1.95).
pub const MAX_TREE_DEPTH: usize = 500;

mod parser;
mod walk;

pub(crate) use parser::Parser;

#[cfg(test)]
mod tests {
    use super::*;

    fn value(text: &str) -> f64 {
        let mut e = parse(text).unwrap();
        e.resolve(&mut |n: &str, _: &Span| match n {
            "pi" => Ok::<_, ()>(Symbol::Const(std::f64::consts::PI)),
            "x" => Ok(Symbol::Const(2.0)),
            _ => Err(()),
        })
        .unwrap();
        e.eval::<f64>(&[], 0.0)
    }

    #[test]
    fn precedence_and_associativity() {
        assert_eq!(value("1 + 2 * 3"), 7.0);
        assert_eq!(value("2 ^ 3 ^ 2"), 512.0);
        assert_eq!(value("-x ^ 2"), -4.0);
        assert_eq!(value("(1 + 2) * 3"), 9.0);
        assert_eq!(value("8 / 2 / 2"), 2.0);
        assert_eq!(value("1.5e-3 * 1000"), 1.5);
        assert!((value("deg(180)") - std::f64::consts::PI).abs() < 1e-15);
        assert!((value("atan2(1, 1) * 4") - std::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn syntax_errors_point_at_the_place() {
        let e = parse("sin(x").unwrap_err();
        assert_eq!(e.span, 5..5);
        let e = parse("foo(1)").unwrap_err();
        assert_eq!(e.span, 0..3);
        assert!(e.message.contains("unknown function"));
        let e = parse("atan2(1)").unwrap_err();
        assert!(e.message.contains("takes 2 arguments"));
        let e = parse("1 2").unwrap_err();
        assert_eq!(e.span, 2..3);
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let deep = format!("{}1{}", "(".repeat(100_000), ")".repeat(100_000));
        assert!(parse(&deep).unwrap_err().message.contains("nested"));
        assert!(parse(&"-".repeat(100_000)).is_err());
        assert!(parse(&"2^".repeat(100_000)).is_err());
        // flat chains are as deep as their operators, for every later recursive walk
        let chain = format!("1{}", "+1".repeat(52_000));
        let e = parse(&chain).unwrap_err();
        assert!(e.message.contains("500 operations deep"), "{}", e.message);
        assert!(parse(&format!("q{}", "*1".repeat(52_000))).is_err());
        assert!(parse(&format!("1{}", "+1".repeat(MAX_TREE_DEPTH - 2))).is_ok());
        let mixed = format!("{}1{}", "1+1+2*(".repeat(150), ")".repeat(150));
        assert!(
            parse(&mixed)
                .unwrap_err()
                .message
                .contains("operations deep")
        );
        let ok = format!("{}1{}", "(".repeat(50), ")".repeat(50));
        assert_eq!(parse(&ok).map(|e| e.kind), Ok(ExprKind::Num(1.0)));
    }
}
