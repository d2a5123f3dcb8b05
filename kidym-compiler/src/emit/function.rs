//! One generated function.

use crate::compile::{ArgGroup, Function, Shape};
use crate::sym::{Arg, Func, Op, Program};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashSet;

/// The tokens of one function; `runtime` is the path of the runtime crate
/// (`::kidym::runtime`).
pub fn function(f: &Function, coordinates: &[String], runtime: &TokenStream) -> TokenStream {
    let names = Names::new(&f.program);
    let name = format_ident!("{}", f.name);
    let doc = format!(" {}", f.doc);
    let dof = Literal::usize_unsuffixed(coordinates.len());
    let mut params = Vec::new();
    let mut arrays = Vec::new();
    let mut patterns = Vec::new();
    for group in &f.args {
        let arg = format_ident!("{}", group.name());
        match group {
            ArgGroup::Time => params.push(quote!(#arg: S)),
            _ => {
                params.push(quote!(#arg: &[S; #dof]));
                let suffix = match group {
                    ArgGroup::Rates => "_v",
                    ArgGroup::Accelerations => "_a",
                    _ => "",
                };
                let idents = coordinates.iter().map(|c| ident(&format!("{c}{suffix}")));
                patterns.push(quote!([#(#idents),*]));
                arrays.push(quote!(*#arg));
            }
        }
    }
    // All arrays are destructured in one statement, so no coordinate name can shadow an
    // argument before it is read.
    let destructure = match patterns.len() {
        0 => quote!(),
        1 => quote!(let #(#patterns)* = #(#arrays)*;),
        _ => quote!(let (#(#patterns),*) = (#(#arrays),*);),
    };
    let body: Vec<TokenStream> = f.program.instrs.iter().map(|i| instr(i, &names)).collect();
    let outs: Vec<TokenStream> = f
        .program
        .outputs
        .iter()
        .map(|&a| names.operand(a))
        .collect();
    let (ret, value) = match f.shape {
        Shape::Scalar => (quote!(S), quote!(#(#outs)*)),
        Shape::Vector(n) => {
            let n = Literal::usize_unsuffixed(n);
            (quote!([S; #n]), quote!([#(#outs),*]))
        }
        Shape::Pose => {
            let (p, q) = outs.split_at(3.min(outs.len()));
            (
                quote!(#runtime::Pose<S>),
                quote!(#runtime::Pose { position: [#(#p),*], orientation: [#(#q),*] }),
            )
        }
        Shape::Poses(n) => {
            let items = outs.chunks(7).map(|c| {
                let (p, q) = (&c[..3], &c[3..]);
                quote!(#runtime::Pose { position: [#(#p),*], orientation: [#(#q),*] })
            });
            let n = Literal::usize_unsuffixed(n);
            (quote!([#runtime::Pose<S>; #n]), quote!([#(#items),*]))
        }
        Shape::Points(n) => {
            let items = outs.chunks(3).map(|c| quote!([#(#c),*]));
            let n = Literal::usize_unsuffixed(n);
            (quote!([[S; 3]; #n]), quote!([#(#items),*]))
        }
        Shape::Twists(n) => {
            let items = outs.chunks(6).map(|c| {
                let (v, w) = (&c[..3], &c[3..]);
                quote!(#runtime::Twist { linear: [#(#v),*], angular: [#(#w),*] })
            });
            let n = Literal::usize_unsuffixed(n);
            (quote!([#runtime::Twist<S>; #n]), quote!([#(#items),*]))
        }
    };
    quote! {
        #[doc = #doc]
        #[inline]
        pub fn #name<S: #runtime::Scalar>(#(#params),*) -> #ret {
            #destructure
            #(#body)*
            #value
        }
    }
}

/// One instruction as a `let`.
fn instr(i: &crate::sym::Instr, names: &Names) -> TokenStream {
    let dst = names.slot(i.dst);
    let a = names.operand(i.a);
    let b = names.operand(i.b);
    let lit = |c: f64| float(c);
    let rhs = match (i.op, i.a, i.b) {
        (Op::SinCos, _, _) => {
            let cos = names.slot(i.dst + 1);
            return quote!(let (#dst, #cos) = #a.sin_cos(););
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
    quote!(let #dst = #rhs;)
}

/// A float literal in its shortest round-trip form (always with a `.` or an exponent).
pub(crate) fn float(c: f64) -> TokenStream {
    let text = format!("{c:?}");
    let lit: Literal = text.parse().unwrap_or_else(|_| Literal::f64_unsuffixed(c));
    quote!(#lit)
}

fn ident(name: &str) -> Ident {
    Ident::new(name, Span::call_site())
}

/// Names of inputs and slots in the generated code.
struct Names {
    inputs: Vec<Ident>,
    slots: Vec<Ident>,
}

impl Names {
    fn new(p: &Program) -> Self {
        let taken: HashSet<&str> = p.inputs.iter().map(String::as_str).collect();
        let prefix = ["t", "x", "v", "tmp"]
            .into_iter()
            .find(|pre| {
                !taken.iter().any(|n| {
                    n.strip_prefix(pre)
                        .is_some_and(|r| !r.is_empty() && r.bytes().all(|b| b.is_ascii_digit()))
                })
            })
            .unwrap_or("tmp_");
        let mut slots: Vec<Option<Ident>> = vec![None; p.slots as usize];
        // sin/cos of an input read as `s_q1`, `c_q1` when those names are free.
        for ins in &p.instrs {
            if let (Op::SinCos, Arg::Input(k)) = (ins.op, ins.a) {
                let base = &p.inputs[k as usize];
                let (s, c) = (format!("s_{base}"), format!("c_{base}"));
                if !taken.contains(s.as_str()) && !taken.contains(c.as_str()) {
                    slots[ins.dst as usize] = Some(ident(&s));
                    slots[ins.dst as usize + 1] = Some(ident(&c));
                }
            }
            if let (Op::Call(f @ (Func::Sin | Func::Cos)), Arg::Input(k)) = (ins.op, ins.a) {
                let n = format!("{}_{}", &f.name()[..1], p.inputs[k as usize]);
                if !taken.contains(n.as_str()) {
                    slots[ins.dst as usize] = Some(ident(&n));
                }
            }
        }
        // The remaining slots are numbered densely in order of appearance.
        let mut next = 0;
        let slots = slots
            .into_iter()
            .map(|s| {
                s.unwrap_or_else(|| {
                    next += 1;
                    ident(&format!("{prefix}{}", next - 1))
                })
            })
            .collect();
        Names {
            inputs: p.inputs.iter().map(|n| ident(n)).collect(),
            slots,
        }
    }

    fn slot(&self, i: u32) -> &Ident {
        &self.slots[i as usize]
    }

    fn operand(&self, a: Arg) -> TokenStream {
        match a {
            Arg::Slot(i) => {
                let s = self.slot(i);
                quote!(#s)
            }
            Arg::Input(i) => {
                let s = &self.inputs[i as usize];
                quote!(#s)
            }
            Arg::Const(c) => {
                let l = float(c);
                quote!(S::cst(#l))
            }
        }
    }
}
