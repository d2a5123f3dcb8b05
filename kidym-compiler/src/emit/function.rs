//! One generated function.

use super::names::{Locals, Names};
use super::registers::{Registers, is_big};
use super::result::result;
use super::signature::{Signature, signature};
use super::tape::{self, Outputs};
use super::trig::{Step, schedule};
use crate::catalogue::{Constants, Function, Shape};
use crate::sym::{Arg, Op};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// What a function's tokens depend on besides the function itself.
pub struct Context<'a> {
    /// The path of the runtime crate (`::kidym::runtime`).
    pub runtime: &'a TokenStream,
    /// The model's constants (sizes, the IK hint coordinate, whether IK is refined).
    pub constants: &'a Constants,
    /// Which of the model's functions are table-driven, by name (`tape::taped`).
    pub taped: &'a [&'a str],
}

/// The tokens of one function.
pub fn function(f: &Function, cx: &Context<'_>) -> TokenStream {
    let runtime = cx.runtime;
    let name = format_ident!("{}", f.name);
    let doc = format!(" {}", f.doc);
    let refine = cx.constants.ik.as_ref().is_some_and(|ik| ik.refine);
    let dof = Literal::usize_unsuffixed(cx.constants.dims.dof);
    let Signature {
        params,
        destructure,
    } = signature(f, cx);
    let mut whole = None;
    let (body, outs, allow) = if cx.taped.contains(&f.name.as_str()) {
        let (body, outputs) = tape::body(f, cx);
        let outs = match outputs {
            Outputs::Each(outs) => outs,
            Outputs::Value(v) => {
                whole = Some(v);
                // only the return type is taken from these
                vec![quote!(_); f.program.outputs.len()]
            }
        };
        (body, outs, quote!())
    } else if is_big(&f.program) {
        // in program order: the registers are allocated on it (so no batched trigonometry)
        let regs = Registers::new(&f.program);
        let (body, outs) = statements(f, &regs, Bind::Assign);
        let declare = regs.declaration();
        let body = quote!(#declare #body);
        // a register that holds one value needs no `mut`, and a value no one reads is
        // still assigned
        (body, outs, quote!(#[allow(unused_mut, unused_assignments)]))
    } else {
        let names = Names::new(&f.program);
        let body = schedule(&f.program).into_iter().map(|step| match step {
            Step::One(k) => instr(&f.program.instrs[k], &names, Bind::Let),
            Step::SinCos(members) => sin_cos_batch(&f.program, &members, &names),
            Step::Atan2(members) => atan2_batch(&f.program, &members, &names),
        });
        let body = quote!(#(#body)*);
        let outs = f.program.outputs.iter().map(|&a| names.operand(a));
        (body, outs.collect(), quote!())
    };
    let (ret, value) = result(f.shape(), &outs, cx);
    let value = whole.unwrap_or(value);
    if f.shape() == Shape::Ik && refine {
        let refined = format_ident!("{}_refined", f.name);
        let refined_doc = format!(
            " {} With the iterations and final residual of the Newton refinement (the robot's wrist axes miss Pieper's condition slightly).",
            f.doc
        );
        return quote! {
            #[doc = #refined_doc]
            #[inline]
            #allow
            pub fn #refined<S: #runtime::Scalar>(#(#params),*) -> #ret {
                #destructure
                #body
                #value
            }
            #[doc = #doc]
            #[inline]
            pub fn #name<S: #runtime::Scalar>(pose: &#runtime::Pose<S>, hint: &[f64; #dof]) -> Result<[S; 6], #runtime::ik::IkError> {
                #refined(pose, hint).map(|(q, _)| q)
            }
        };
    }
    quote! {
        #[doc = #doc]
        #[inline]
        #allow
        pub fn #name<S: #runtime::Scalar>(#(#params),*) -> #ret {
            #destructure
            #body
            #value
        }
    }
}

/// How an instruction binds its result.
#[derive(Clone, Copy)]
enum Bind {
    /// `let t3 = ..;` — a new local per value.
    Let,
    /// `r3 = ..;` — to a register declared before.
    Assign,
}

/// The instructions of `f` as statements, and its outputs as expressions.
fn statements(f: &Function, names: &impl Locals, bind: Bind) -> (TokenStream, Vec<TokenStream>) {
    let body = f.program.instrs.iter().map(|i| instr(i, names, bind));
    let outs = f.program.outputs.iter().map(|&a| names.operand(a));
    (quote!(#(#body)*), outs.collect())
}

/// One instruction as a statement.
fn instr(i: &crate::sym::Instr, names: &impl Locals, bind: Bind) -> TokenStream {
    let dst = names.slot(i.dst);
    let a = names.operand(i.a);
    let b = names.operand(i.b);
    let lit = |c: f64| float(c);
    let rhs = match (i.op, i.a, i.b) {
        (Op::SinCos, _, _) => {
            let cos = names.slot(i.dst + 1);
            return match bind {
                Bind::Let => quote!(let (#dst, #cos) = #a.sin_cos();),
                Bind::Assign => quote!((#dst, #cos) = #a.sin_cos();),
            };
        }
        (Op::Add, _, Arg::Const(c)) if c < 0.0 => {
            let c = lit(-c);
            quote!(#a - #c)
        }
        (Op::Add, _, Arg::Const(c)) => {
            let c = lit(c);
            quote!(#a + #c)
        }
        (Op::Sub, _, Arg::Const(c)) => {
            let c = lit(c);
            quote!(#a - #c)
        }
        (Op::Mul, _, Arg::Const(c)) => {
            let c = lit(c);
            quote!(#a * #c)
        }
        (Op::Div, _, Arg::Const(c)) => {
            let c = lit(c);
            quote!(#a / #c)
        }
        (Op::Add, _, _) => quote!(#a + #b),
        (Op::Sub, _, _) => quote!(#a - #b),
        (Op::Mul, _, _) => quote!(#a * #b),
        (Op::Div, _, _) => quote!(#a / #b),
        (Op::Neg, _, _) => quote!(-#a),
        (Op::Call(f), _, _) => {
            let m = format_ident!("{}", f.name());
            quote!(#a.#m())
        }
        (Op::Atan2, _, _) => quote!(#a.atan2(#b)),
        (Op::Pow, _, _) => quote!(#a.powf(#b)),
        (Op::Select, _, _) => {
            let c = names.operand(i.c);
            quote!(if #c.value() > 0.0 { #a } else { #b })
        }
    };
    match bind {
        Bind::Let => quote!(let #dst = #rhs;),
        Bind::Assign => quote!(#dst = #rhs;),
    }
}

/// The sines and cosines `members` as one batched call (`_` for the half of a lone `sin`
/// or `cos` nothing reads).
fn sin_cos_batch(p: &crate::sym::Program, members: &[usize], names: &Names) -> TokenStream {
    let ins = members.iter().map(|&k| &p.instrs[k]);
    let slot = |k: u32| {
        let s = names.slot(k);
        quote!(#s)
    };
    let (sines, cosines): (Vec<_>, Vec<_>) = ins
        .clone()
        .map(|i| match i.op {
            Op::Call(crate::sym::Func::Sin) => (slot(i.dst), quote!(_)),
            Op::Call(_) => (quote!(_), slot(i.dst)),
            _ => (slot(i.dst), slot(i.dst + 1)),
        })
        .unzip();
    let angles = ins.map(|i| names.operand(i.a));
    quote!(let ([#(#sines),*], [#(#cosines),*]) = S::sin_cos_n([#(#angles),*]);)
}

/// The arctangents `members` as one batched call.
fn atan2_batch(p: &crate::sym::Program, members: &[usize], names: &Names) -> TokenStream {
    let ins = members.iter().map(|&k| &p.instrs[k]);
    let angles = ins.clone().map(|i| names.slot(i.dst));
    let ys = ins.clone().map(|i| names.operand(i.a));
    let xs = ins.map(|i| names.operand(i.b));
    quote!(let [#(#angles),*] = S::atan2_n([#(#ys),*], [#(#xs),*]);)
}

/// A float literal in its shortest round-trip form (always with a `.` or an exponent).
pub(crate) fn float(c: f64) -> TokenStream {
    // forward dynamics of a model with a joint that moves no mass divides by a zero pivot
    if c.is_nan() {
        return quote!(f64::NAN);
    } else if c.is_infinite() {
        return if c > 0.0 {
            quote!(f64::INFINITY)
        } else {
            quote!(f64::NEG_INFINITY)
        };
    }
    let text = format!("{c:?}");
    let lit: Literal = text.parse().unwrap_or_else(|_| Literal::f64_unsuffixed(c));
    quote!(#lit)
}
