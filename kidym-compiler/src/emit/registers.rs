//! Locals of a big function: a few reused registers instead of one `let` per instruction.
//!
//! Each `let` opens a lexical scope nested in the one before, and rustc's debug
//! information nests them the same way: LLVM walks that nesting recursively, and tens of
//! thousands of `let`s (the dynamics of a serial chain of 32 joints or more) overflow
//! rustc's stack in a default `cargo build`. A function of more than [`BIG`] instructions is
//! therefore emitted with all its locals declared by one statement — one scope — and
//! each instruction an assignment to a register that a value no longer needed has freed.
//! Fewer locals also keep the unoptimised stack frame small.

use super::names::{Locals, ident, numbered_prefix};
use crate::sym::{Arg, Op, Program};
use proc_macro2::{Ident, TokenStream};
use quote::quote;
use std::collections::HashSet;

/// Functions with more instructions than this get registers; smaller ones (every
/// function of the shipped models: 1 713 at most) keep one named `let` per instruction.
pub const BIG: usize = 2048;

/// Whether `p` is emitted with registers.
pub(super) fn is_big(p: &Program) -> bool {
    p.instrs.len() > BIG
}

/// The register of every slot of a program, and the registers' names.
pub(super) struct Registers {
    inputs: Vec<Ident>,
    /// The register each slot's value lives in.
    of_slot: Vec<u32>,
    /// Register names.
    names: Vec<Ident>,
    /// Whether a register is assigned more than once (declared `mut`).
    reused: Vec<bool>,
}

/// The slots an instruction reads.
fn reads(i: &crate::sym::Instr) -> impl Iterator<Item = u32> {
    let args: &[Arg] = match i.op {
        Op::Neg | Op::Call(_) | Op::SinCos => &[i.a][..],
        Op::Select => &[i.a, i.b, i.c][..],
        _ => &[i.a, i.b][..],
    };
    let slots: Vec<u32> = args
        .iter()
        .filter_map(|a| match a {
            Arg::Slot(s) => Some(*s),
            _ => None,
        })
        .collect();
    slots.into_iter()
}

/// The slots an instruction writes.
fn writes(i: &crate::sym::Instr) -> std::ops::Range<u32> {
    let n = if i.op == Op::SinCos { 2 } else { 1 };
    i.dst..i.dst + n
}

impl Registers {
    /// Registers for `p`: a slot's register is freed after the instruction that reads it
    /// last (outputs live to the end), and the next value takes the most recently freed.
    pub(super) fn new(p: &Program) -> Self {
        Self::allocate(p, true)
    }

    /// Registers for a program whose outputs are stored as soon as they are computed (the
    /// tape's): an output no later instruction reads frees its register at once.
    pub(super) fn stored(p: &Program) -> Self {
        Self::allocate(p, false)
    }

    /// Registers for `p`, outputs kept to the end or not.
    fn allocate(p: &Program, outputs_to_end: bool) -> Self {
        const LIVE_TO_END: usize = usize::MAX;
        // index of the last instruction reading each slot; None if no one reads it
        let mut last: Vec<Option<usize>> = vec![None; p.slots as usize];
        for (k, i) in p.instrs.iter().enumerate() {
            for s in reads(i) {
                last[s as usize] = Some(k);
            }
        }
        for a in p.outputs.iter().filter(|_| outputs_to_end) {
            if let Arg::Slot(s) = a {
                last[*s as usize] = Some(LIVE_TO_END);
            }
        }
        let mut of_slot = vec![0u32; p.slots as usize];
        let mut assigned: Vec<u32> = Vec::new();
        let mut free: Vec<u32> = Vec::new();
        for (k, i) in p.instrs.iter().enumerate() {
            let mut done = Vec::new();
            for s in reads(i) {
                if last[s as usize] == Some(k) && !done.contains(&s) {
                    done.push(s);
                    free.push(of_slot[s as usize]);
                }
            }
            for d in writes(i) {
                let r = free.pop().unwrap_or_else(|| {
                    assigned.push(0);
                    (assigned.len() - 1) as u32
                });
                assigned[r as usize] += 1;
                of_slot[d as usize] = r;
            }
            // a value no one reads (the cosine of a sine-cosine pair) frees its register at once
            for d in writes(i) {
                if last[d as usize].is_none() {
                    free.push(of_slot[d as usize]);
                }
            }
        }
        let taken: HashSet<String> = p.inputs.iter().cloned().collect();
        let prefix = numbered_prefix(&["r", "reg", "tmp"], &taken);
        Registers {
            inputs: p.inputs.iter().map(|n| ident(n)).collect(),
            of_slot,
            names: (0..assigned.len())
                .map(|r| ident(&format!("{prefix}{r}")))
                .collect(),
            reused: assigned.iter().map(|&n| n > 1).collect(),
        }
    }

    /// How many registers the function declares.
    pub(super) fn count(&self) -> usize {
        self.names.len()
    }

    /// The register slot `s`'s value lives in.
    pub(super) fn of(&self, s: u32) -> u32 {
        self.of_slot[s as usize]
    }

    /// The one statement that declares every register: `let [mut r0, r1, ..]: [S; n];`.
    pub(super) fn declaration(&self) -> TokenStream {
        let n = proc_macro2::Literal::usize_unsuffixed(self.names.len());
        let items = self
            .names
            .iter()
            .zip(&self.reused)
            .map(|(r, &m)| if m { quote!(mut #r) } else { quote!(#r) });
        quote!(let [#(#items),*]: [S; #n];)
    }
}

impl Locals for Registers {
    fn slot(&self, i: u32) -> &Ident {
        &self.names[self.of_slot[i as usize] as usize]
    }

    fn input(&self, i: u32) -> &Ident {
        &self.inputs[i as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sym::Graph;

    /// A long chain of sums that reads each value once needs two registers, and every
    /// register read holds the value its instruction wrote (checked by replaying the
    /// program on register names).
    #[test]
    fn a_chain_reuses_its_registers_and_keeps_every_value() {
        let mut g = Graph::new();
        let x = g.var("x");
        let mut e = x;
        let mut outs = Vec::new();
        for k in 0..3000 {
            let s = g.sin(e);
            e = g.add(s, x);
            if k % 1000 == 0 {
                outs.push(e);
            }
        }
        outs.push(e);
        let p = g.lower("f", &[g.var_id("x").unwrap()], &outs).unwrap();
        let r = Registers::new(&p);
        assert!(r.count() <= outs.len() + 2, "{} registers", r.count());
        // replay: which slot each register holds; every read must find its slot
        let mut holds: Vec<Option<u32>> = vec![None; r.count()];
        for i in &p.instrs {
            for s in reads(i) {
                assert_eq!(holds[r.of_slot[s as usize] as usize], Some(s));
            }
            for d in writes(i) {
                holds[r.of_slot[d as usize] as usize] = Some(d);
            }
        }
        for a in &p.outputs {
            if let Arg::Slot(s) = a {
                assert_eq!(holds[r.of_slot[*s as usize] as usize], Some(*s));
            }
        }
    }
}
