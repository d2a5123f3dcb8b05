//! What a generated function returns, built from its program's outputs by the shape in
//! its catalogue entry: arrays, poses, twists, or the IK's typed hand-over to the runtime.

use super::function::Context;
use crate::catalogue::{CLOSED_FORM, POINTS_FIT, Shape};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// The return type and the final expression of a function of `shape` whose outputs are
/// `outs`.
pub(super) fn result(
    shape: Shape,
    outs: &[TokenStream],
    cx: &Context<'_>,
) -> (TokenStream, TokenStream) {
    let runtime = cx.runtime;
    let dims = &cx.constants.dims;
    let refine = cx.constants.ik.as_ref().is_some_and(|ik| ik.refine);
    let dof = Literal::usize_unsuffixed(dims.dof);
    match shape {
        Shape::Scalar => (quote!(S), quote!(#(#outs)*)),
        Shape::PerCoordinate => (quote!([S; #dof]), quote!([#(#outs),*])),
        Shape::Pose => (quote!(#runtime::Pose<S>), pose(runtime, outs)),
        Shape::PosePerBody => {
            let n = dims.bodies;
            let items = outs.chunks(7).map(|c| pose(runtime, c));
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
        Shape::Jacobian => (quote!([[S; #dof]; 6]), rows(outs, dims.dof)),
        Shape::Matrix => (quote!([[S; #dof]; #dof]), rows(outs, dims.dof)),
        Shape::Ik if !refine => {
            let finish = ik_finish(runtime, outs, &quote!(hint), Refine::No, false);
            (quote!(Result<[S; 6], #runtime::ik::IkError>), finish)
        }
        // Refined: the straight-line code reports what Newton did; a wrapper drops it.
        Shape::Ik => (
            quote!(Result<([S; 6], #runtime::ik::Refinement), #runtime::ik::IkError>),
            ik_finish(runtime, outs, &quote!(hint), Refine::Reported, false),
        ),
        // One pose for all configurations: checked once, then each one finished.
        Shape::IkAll => {
            let per = Shape::Ik.outputs(dims);
            let items = outs.chunks(per).enumerate().map(|(k, c)| {
                let k = Literal::usize_unsuffixed(k);
                let how = if refine { Refine::Silent } else { Refine::No };
                ik_finish(runtime, c, &quote!(&hints[#k]), how, true)
            });
            let n = Literal::usize_unsuffixed(dims.configurations);
            (
                quote!([Result<[S; 6], #runtime::ik::IkError>; #n]),
                quote!(match #runtime::ik::check_pose(pose) {
                    Err(e) => [Err(e); #n],
                    Ok(()) => [#(#items),*],
                }),
            )
        }
        Shape::MotionPose => {
            let pose = pose(runtime, outs);
            (
                quote!(Result<#runtime::Pose<S>, #runtime::ik::IkError>),
                quote!(Ok(#pose)),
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
            let fit = fields(&quote!(#runtime::ik::PointsFit), &POINTS_FIT, outs);
            (
                quote!(Result<#runtime::Pose<S>, #runtime::ik::IkError>),
                quote!(#runtime::ik::pose_from_points(&#fit, POINT_TOLERANCE)),
            )
        }
    }
}

/// A `Pose` literal of seven outputs: position, then orientation.
fn pose(runtime: &TokenStream, outs: &[TokenStream]) -> TokenStream {
    let (p, q) = outs.split_at(3.min(outs.len()));
    quote!(#runtime::Pose { position: [#(#p),*], orientation: [#(#q),*] })
}

/// `[[..], ..]`: the outputs as rows of `len` numbers each.
fn rows(outs: &[TokenStream], len: usize) -> TokenStream {
    let rows = outs.chunks(len.max(1)).map(|c| quote!([#(#c),*]));
    quote!([#(#rows),*])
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

/// `finish` (and Newton refinement) of one configuration's raw outputs; `finish_checked`
/// where `ik_all` checked the pose before.
fn ik_finish(
    runtime: &TokenStream,
    raw: &[TokenStream],
    hint: &TokenStream,
    how: Refine,
    checked: bool,
) -> TokenStream {
    let solution = fields(&quote!(#runtime::ik::ClosedForm), &CLOSED_FORM, raw);
    let f = format_ident!("{}", if checked { "finish_checked" } else { "finish" });
    let finish = quote!(#runtime::ik::#f(&#solution, pose, &RANGES, #hint, IK_REACH_TOLERANCE));
    let refined = quote!(#finish.and_then(|q| #runtime::ik::refine(q, pose, |q| forward_kinematics(q), |q| jacobian(q), MAX_ITERATIONS, &RANGES, #hint)));
    match how {
        Refine::No => finish,
        Refine::Reported => refined,
        Refine::Silent => quote!(#refined.map(|(q, _)| q)),
    }
}
