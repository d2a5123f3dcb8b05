//! Where a generated function computes its sines, cosines and arctangents: every `sin_cos`,
//! `sin` or `cos` whose angle can be ready at the same point goes into one batched
//! `S::sin_cos_n` call, and every `atan2` likewise into one `S::atan2_n`, which `f64` runs
//! as SIMD lanes (`kidym_runtime::Scalar::sin_cos_n`, `Scalar::atan2_n`; a lone `sin` or
//! `cos` drops the other half of its lane).
//!
//! The transcendental level of an instruction is the number of sines, cosines and
//! arctangents on its longest dependency chain (one counts itself): the batched calls of
//! level 1 depend on none, those of level 2 on level-1 results only, and so on. All the
//! sines and cosines of one level form one batch, all its arctangents another, each placed
//! where the first of its members is reached in the program's order, after the
//! instructions its members' arguments need (hoisted there). Counting both kinds in one
//! level keeps the placement acyclic: a member's arguments depend only on batches of lower
//! levels. Every other instruction keeps its order. Reordering is safe because the program
//! is in single assignment (one slot per value) and has no side effects; results are the
//! same bits because each lane of `sin_cos_n` is `sin_cos` of its angle and each lane of
//! `atan2_n` is `atan2` of its pair.

use crate::sym::{Arg, Func, Op, Program};
use std::collections::HashMap;

/// One step of a function body.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Step {
    /// The instruction at this index, as it is.
    One(usize),
    /// The sine and cosine instructions at these indices, in one batched call.
    SinCos(Vec<usize>),
    /// The `atan2` instructions at these indices, in one batched call.
    Atan2(Vec<usize>),
}

/// Which batched call an instruction may join.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Kind {
    SinCos,
    Atan2,
}

/// The instructions that compute the slots `i` reads.
fn deps<'a>(p: &'a Program, def: &'a [usize], i: usize) -> impl Iterator<Item = usize> + 'a {
    let ins = &p.instrs[i];
    [ins.a, ins.b, ins.c]
        .into_iter()
        .filter_map(move |a| match a {
            Arg::Slot(s) => Some(def[s as usize]),
            _ => None,
        })
}

/// Whether instruction `i` computes a sine or a cosine (or both).
pub(super) fn is_trig(p: &Program, i: usize) -> bool {
    matches!(
        p.instrs[i].op,
        Op::SinCos | Op::Call(Func::Sin) | Op::Call(Func::Cos)
    )
}

/// Whether instruction `i` counts toward the transcendental level: a sine, cosine or
/// `atan2`.
fn is_transcendental(p: &Program, i: usize) -> bool {
    is_trig(p, i) || p.instrs[i].op == Op::Atan2
}

/// The batch instruction `i` may join: a sine or cosine of an angle of type `S` (not of a
/// constant literal), or an `atan2` of two such operands.
fn batch_kind(p: &Program, i: usize) -> Option<Kind> {
    let ins = &p.instrs[i];
    let of_s = |a: Arg| !matches!(a, Arg::Const(_));
    if is_trig(p, i) && of_s(ins.a) {
        Some(Kind::SinCos)
    } else if ins.op == Op::Atan2 && of_s(ins.a) && of_s(ins.b) {
        Some(Kind::Atan2)
    } else {
        None
    }
}

/// The steps of `p`'s body: every instruction once, each after the ones it reads.
pub(super) fn schedule(p: &Program) -> Vec<Step> {
    let n = p.instrs.len();
    let mut def = vec![usize::MAX; p.slots as usize];
    for (k, ins) in p.instrs.iter().enumerate() {
        def[ins.dst as usize] = k;
        if ins.op == Op::SinCos {
            def[ins.dst as usize + 1] = k;
        }
    }
    // operands come before their readers, so one forward pass gives every level
    let mut level = vec![0u32; n];
    let mut batches: HashMap<(Kind, u32), Vec<usize>> = HashMap::new();
    for k in 0..n {
        let l = deps(p, &def, k).map(|d| level[d]).max().unwrap_or(0);
        level[k] = l + u32::from(is_transcendental(p, k));
        if let Some(kind) = batch_kind(p, k) {
            batches.entry((kind, level[k])).or_default().push(k);
        }
    }
    let mut done = vec![false; n];
    let mut steps = Vec::with_capacity(n);
    // depth-first, iteratively (dependency chains can be thousands long): `(k, false)`
    // asks for k's dependencies, `(k, true)` places k once they are placed
    let mut stack: Vec<(usize, bool)> = Vec::new();
    for top in 0..n {
        stack.push((top, false));
        while let Some((k, ready)) = stack.pop() {
            if done[k] {
                continue;
            }
            let kind = batch_kind(p, k);
            let group: Vec<usize> = match kind.and_then(|kind| batches.get(&(kind, level[k]))) {
                Some(b) => b.clone(),
                None => vec![k],
            };
            if !ready {
                stack.push((k, true));
                for &m in &group {
                    stack.extend(deps(p, &def, m).filter(|&d| !done[d]).map(|d| (d, false)));
                }
                continue;
            }
            for &m in &group {
                done[m] = true;
            }
            steps.push(match kind {
                _ if group.len() == 1 => Step::One(k),
                Some(Kind::SinCos) => Step::SinCos(group),
                Some(Kind::Atan2) => Step::Atan2(group),
                None => Step::One(k),
            });
        }
    }
    steps
}

#[cfg(test)]
mod tests {
    use super::{Step, schedule};
    use crate::sym::{Graph, Program};

    /// Each step's kind and size: `('1', 1)`, `('s', n)` or `('a', n)`, sorted.
    fn batches(steps: &[Step]) -> Vec<(char, usize)> {
        let mut b: Vec<(char, usize)> = steps
            .iter()
            .filter_map(|s| match s {
                Step::SinCos(m) => Some(('s', m.len())),
                Step::Atan2(m) => Some(('a', m.len())),
                Step::One(_) => None,
            })
            .collect();
        b.sort_unstable();
        b
    }

    /// Every instruction exactly once, each after the ones it reads.
    fn check_order(p: &Program, steps: &[Step]) {
        let members = |s: &Step| match s {
            Step::One(k) => vec![*k],
            Step::SinCos(m) | Step::Atan2(m) => m.clone(),
        };
        let mut order: Vec<usize> = steps.iter().flat_map(members).collect();
        let placed = order.clone();
        order.sort_unstable();
        assert_eq!(order, (0..p.instrs.len()).collect::<Vec<_>>());
        let mut seen = std::collections::HashSet::new();
        for s in steps {
            let ks = members(s);
            for &k in &ks {
                let i = &p.instrs[k];
                for a in [i.a, i.b, i.c] {
                    if let crate::sym::Arg::Slot(slot) = a {
                        assert!(seen.contains(&slot), "{placed:?}");
                    }
                }
            }
            for &k in &ks {
                seen.insert(p.instrs[k].dst);
                seen.insert(p.instrs[k].dst + 1);
            }
        }
    }

    #[test]
    fn ready_angles_share_one_batch_and_the_next_level_another() {
        let mut g = Graph::new();
        let (ea, eb) = (g.var("a"), g.var("b"));
        // level 1: sin_cos a, cos(b/2); level 2: sin(sin a · b)
        let sa = g.sin(ea);
        let ca = g.cos(ea);
        let half = g.scale(0.5, eb);
        let ch = g.cos(half);
        let x = g.mul(sa, eb);
        let sx = g.sin(x);
        let out = g.add(ca, ch);
        let out = g.add(out, sx);
        let (a, b) = (g.var_id("a").unwrap(), g.var_id("b").unwrap());
        let p = g.lower("f", &[a, b], &[out]).unwrap();
        let steps = schedule(&p);
        assert_eq!(batches(&steps), [('s', 2)], "{steps:?}");
        check_order(&p, &steps);
    }

    #[test]
    fn arctangents_batch_by_the_same_levels_as_sines() {
        let mut g = Graph::new();
        let (ea, eb) = (g.var("a"), g.var("b"));
        // level 1: atan2(a, b), atan2(2b, a) and sin a, cos b; level 2: sin of the first
        // angle, cos of the second, and atan2(sin a, cos b); level 3: atan2 of the level-2
        // sine and cosine
        let y1 = g.atan2(ea, eb);
        let b2 = g.scale(2.0, eb);
        let y2 = g.atan2(b2, ea);
        let s1 = g.sin(ea);
        let c2 = g.cos(eb);
        let s3 = g.sin(y1);
        let c3 = g.cos(y2);
        let z = g.atan2(s3, c3);
        let w = g.atan2(s1, c2);
        let out = g.add(z, w);
        let (a, b) = (g.var_id("a").unwrap(), g.var_id("b").unwrap());
        let p = g.lower("f", &[a, b], &[out]).unwrap();
        let steps = schedule(&p);
        assert_eq!(batches(&steps), [('a', 2), ('s', 2), ('s', 2)], "{steps:?}");
        check_order(&p, &steps);
    }
}
