//! One generated function.

use crate::catalogue::{ArgGroup, CLOSED_FORM, Constants, Function, POINTS_FIT, Shape};
use crate::sym::{Arg, Func, Op, Program};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashSet;

/// What a function's tokens depend on besides the function itself.
pub struct Context<'a> {
    /// The path of the runtime crate (`::kidym::runtime`).
    pub runtime: &'a TokenStream,
    /// The model's constants (sizes, the IK hint coordinate, whether IK is refined).
    pub constants: &'a Constants,
}

/// The tokens of one function.
pub fn function(f: &Function, cx: &Context<'_>) -> TokenStream {
    let runtime = cx.runtime;
    let names = Names::new(&f.program);
    let name = format_ident!("{}", f.name);
    let doc = format!(" {}", f.doc);
    let dims = &cx.constants.dims;
    let ik = cx.constants.ik.as_ref();
    let hint_index = Literal::usize_unsuffixed(ik.map_or(0, |ik| ik.hint_coordinate));
    let refine = ik.is_some_and(|ik| ik.refine);
    let dof = Literal::usize_unsuffixed(dims.dof);
    let mut params = Vec::new();
    let mut arrays = Vec::new();
    let mut patterns = Vec::new();
    let mut inputs = f.program.inputs.iter().map(|n| ident(n));
    let mut take = |n: usize| -> Vec<Ident> { inputs.by_ref().take(n).collect() };
    for group in f.args() {
        let arg = format_ident!("{}", group.name());
        match group {
            ArgGroup::Time => {
                let t = take(1);
                params.push(quote!(#arg: S));
                patterns.push(quote!(#(#t)*));
                arrays.push(quote!(#arg));
            }
            ArgGroup::Coordinates | ArgGroup::Rates | ArgGroup::Accelerations => {
                let idents = take(dims.dof);
                params.push(quote!(#arg: &[S; #dof]));
                patterns.push(quote!([#(#idents),*]));
                arrays.push(quote!(*#arg));
            }
            ArgGroup::Pose => {
                let (p, o) = (take(3), take(4));
                params.push(quote!(#arg: &#runtime::Pose<S>));
                patterns.push(quote!([#(#p),*]));
                patterns.push(quote!([#(#o),*]));
                arrays.push(quote!(#arg.position));
                arrays.push(quote!(#arg.orientation));
            }
            ArgGroup::Hint => {
                let h = take(1);
                let i = &hint_index;
                params.push(quote!(#arg: &[f64; #dof]));
                patterns.push(quote!(#(#h)*));
                arrays.push(quote!(S::cst(#arg[#i])));
            }
            ArgGroup::Hints => {
                let n = dims.configurations;
                let h = take(n);
                let i = &hint_index;
                let nl = Literal::usize_unsuffixed(n);
                let ks = (0..n).map(Literal::usize_unsuffixed);
                params.push(quote!(#arg: &[[f64; #dof]; #nl]));
                patterns.push(quote!([#(#h),*]));
                arrays.push(quote!([#(S::cst(#arg[#ks][#i])),*]));
            }
            ArgGroup::Points => {
                let (a, b, c) = (take(3), take(3), take(3));
                params.push(quote!(#arg: &[[S; 3]; 3]));
                patterns.push(quote!([[#(#a),*], [#(#b),*], [#(#c),*]]));
                arrays.push(quote!(*#arg));
            }
        }
    }
    // All arguments are destructured in one statement, so no input name can shadow an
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
    let (ret, value) = match f.shape() {
        Shape::Scalar => (quote!(S), quote!(#(#outs)*)),
        Shape::PerCoordinate => (quote!([S; #dof]), quote!([#(#outs),*])),
        Shape::Pose => {
            let (p, q) = outs.split_at(3.min(outs.len()));
            (
                quote!(#runtime::Pose<S>),
                quote!(#runtime::Pose { position: [#(#p),*], orientation: [#(#q),*] }),
            )
        }
        Shape::PosePerBody => {
            let n = dims.bodies;
            let items = outs.chunks(7).map(|c| {
                let (p, q) = (&c[..3], &c[3..]);
                quote!(#runtime::Pose { position: [#(#p),*], orientation: [#(#q),*] })
            });
            let n = Literal::usize_unsuffixed(n);
            (quote!([#runtime::Pose<S>; #n]), quote!([#(#items),*]))
        }
        Shape::PointPerPoint => {
            let n = dims.points;
            let items = outs.chunks(3).map(|c| quote!([#(#c),*]));
            let n = Literal::usize_unsuffixed(n);
            (quote!([[S; 3]; #n]), quote!([#(#items),*]))
        }
        Shape::TwistPerBody => {
            let n = dims.bodies;
            let items = outs.chunks(6).map(|c| {
                let (v, w) = (&c[..3], &c[3..]);
                quote!(#runtime::Twist { linear: [#(#v),*], angular: [#(#w),*] })
            });
            let n = Literal::usize_unsuffixed(n);
            (quote!([#runtime::Twist<S>; #n]), quote!([#(#items),*]))
        }
        Shape::Jacobian => {
            let rows = outs.chunks(dims.dof.max(1)).map(|c| quote!([#(#c),*]));
            (quote!([[S; #dof]; 6]), quote!([#(#rows),*]))
        }
        Shape::Ik if !refine => {
            let finish = ik_finish(runtime, &outs, &quote!(hint), Refine::No);
            (quote!(Result<[S; 6], #runtime::ik::IkError>), finish)
        }
        // Refined: the straight-line code reports what Newton did; a wrapper drops it.
        Shape::Ik => (
            quote!(Result<([S; 6], #runtime::ik::Refinement), #runtime::ik::IkError>),
            ik_finish(runtime, &outs, &quote!(hint), Refine::Reported),
        ),
        Shape::IkAll => {
            let per = Shape::Ik.outputs(dims);
            let items = outs.chunks(per).enumerate().map(|(k, c)| {
                let k = Literal::usize_unsuffixed(k);
                let how = if refine { Refine::Silent } else { Refine::No };
                ik_finish(runtime, c, &quote!(&hints[#k]), how)
            });
            let n = Literal::usize_unsuffixed(dims.configurations);
            (
                quote!([Result<[S; 6], #runtime::ik::IkError>; #n]),
                quote!([#(#items),*]),
            )
        }
        Shape::MotionPose => {
            let (p, o) = outs.split_at(3);
            (
                quote!(Result<#runtime::Pose<S>, #runtime::ik::IkError>),
                quote!(Ok(#runtime::Pose { position: [#(#p),*], orientation: [#(#o),*] })),
            )
        }
        Shape::MotionPoints => {
            let pts = outs.chunks(3).map(|c| quote!([#(#c),*]));
            (
                quote!(Result<#runtime::Pose<S>, #runtime::ik::IkError>),
                quote!(tool_pose_from_points(&[#(#pts),*])),
            )
        }
        Shape::PointsPose => {
            let fit = fields(&quote!(#runtime::ik::PointsFit), &POINTS_FIT, &outs);
            (
                quote!(Result<#runtime::Pose<S>, #runtime::ik::IkError>),
                quote!(#runtime::ik::pose_from_points(&#fit, POINT_TOLERANCE)),
            )
        }
    };
    if f.shape() == Shape::Ik && refine {
        let refined = format_ident!("{}_refined", f.name);
        let refined_doc = format!(
            " {} With the iterations and final residual of the Newton refinement (the robot's wrist axes miss Pieper's condition slightly).",
            f.doc
        );
        return quote! {
            #[doc = #refined_doc]
            #[inline]
            pub fn #refined<S: #runtime::Scalar>(#(#params),*) -> #ret {
                #destructure
                #(#body)*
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
        pub fn #name<S: #runtime::Scalar>(#(#params),*) -> #ret {
            #destructure
            #(#body)*
            #value
        }
    }
}

/// A struct literal `path { field: [..], .. }` of a program's outputs, in the order and
/// lengths of the catalogue's `parts` (a field of length one is a number, not an array).
fn fields(path: &TokenStream, parts: &[(&str, usize)], outs: &[TokenStream]) -> TokenStream {
    let mut rest = outs;
    let items = parts.iter().map(|&(name, len)| {
        let (these, more) = rest.split_at(len.min(rest.len()));
        rest = more;
        let name = format_ident!("{name}");
        if len == 1 {
            quote!(#name: #(#these)*)
        } else {
            quote!(#name: [#(#these),*])
        }
    });
    quote!(#path { #(#items),* })
}

/// Whether and how a configuration's closed-form solution is refined by Newton's method.
#[derive(Clone, Copy)]
enum Refine {
    /// Exact wrist: the closed form is the answer.
    No,
    /// Refined; the result carries the [`kidym_runtime::ik::Refinement`].
    Reported,
    /// Refined; only the joint values are returned.
    Silent,
}

/// `finish` (and Newton refinement) of one configuration's raw outputs.
fn ik_finish(
    runtime: &TokenStream,
    raw: &[TokenStream],
    hint: &TokenStream,
    how: Refine,
) -> TokenStream {
    let solution = fields(&quote!(#runtime::ik::ClosedForm), &CLOSED_FORM, raw);
    let finish = quote!(#runtime::ik::finish(&#solution, pose, &RANGES, #hint, IK_REACH_TOLERANCE));
    let refined = quote!(#finish.and_then(|q| #runtime::ik::refine(q, pose, |q| forward_kinematics(q), |q| jacobian(q), MAX_ITERATIONS, &RANGES, #hint)));
    match how {
        Refine::No => finish,
        Refine::Reported => refined,
        Refine::Silent => quote!(#refined.map(|(q, _)| q)),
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

/// Names a slot may not take: the arguments and module items a function body reads after
/// its `let`s, and the scalar type.
const RESERVED: &[&str] = &[
    "t",
    "q",
    "qd",
    "qdd",
    "pose",
    "hint",
    "hints",
    "points",
    "S",
    "RANGES",
    "POINT_TOLERANCE",
    "IK_REACH_TOLERANCE",
    "MAX_ITERATIONS",
    "forward_kinematics",
    "jacobian",
    "tool_pose_from_points",
];

/// Whether `name` can be a local variable of generated code: an identifier, not a keyword,
/// not reserved.
fn usable(name: &str) -> bool {
    !RESERVED.contains(&name) && syn::parse_str::<Ident>(name).is_ok()
}

impl Names {
    fn new(p: &Program) -> Self {
        let mut taken: HashSet<String> = p.inputs.iter().cloned().collect();
        let mut slots: Vec<Option<Ident>> = vec![None; p.slots as usize];
        let mut claim = |slots: &mut Vec<Option<Ident>>, k: usize, name: &str| {
            if slots[k].is_some() || !usable(name) {
                return;
            }
            // a second value of one name (a body's value seen twice) gets a number
            let mut candidate = name.to_string();
            let mut n = 2;
            while taken.contains(&candidate) {
                candidate = format!("{name}_{n}");
                n += 1;
            }
            slots[k] = Some(ident(&candidate));
            taken.insert(candidate);
        };
        // values the mechanics named: a body's angular velocity, a drive's value, ...
        for (k, name) in p.slot_names.iter().enumerate() {
            if let Some(name) = name {
                claim(&mut slots, k, name);
            }
        }
        // sin/cos of an input read as `s_q1`, `c_q1`.
        for ins in &p.instrs {
            if let (Op::SinCos, Arg::Input(k)) = (ins.op, ins.a) {
                let base = &p.inputs[k as usize];
                claim(&mut slots, ins.dst as usize, &format!("s_{base}"));
                claim(&mut slots, ins.dst as usize + 1, &format!("c_{base}"));
            }
            if let (Op::Call(f @ (Func::Sin | Func::Cos)), Arg::Input(k)) = (ins.op, ins.a) {
                let n = format!("{}_{}", &f.name()[..1], p.inputs[k as usize]);
                claim(&mut slots, ins.dst as usize, &n);
            }
        }
        let prefix = ["t", "x", "v", "tmp"]
            .into_iter()
            .find(|pre| {
                !taken.iter().any(|n| {
                    n.strip_prefix(pre)
                        .is_some_and(|r| !r.is_empty() && r.bytes().all(|b| b.is_ascii_digit()))
                })
            })
            .unwrap_or("tmp_");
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
