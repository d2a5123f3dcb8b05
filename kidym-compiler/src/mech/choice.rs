//! Choosing between two constructions of one result by their operation counts, for the
//! results that have a construction cheaper for small trees and one that scales
//! ([`super::coriolis`], [`super::forward`]).

use super::Mechanics;
use crate::sym::{ExprId, Node, OpCount, VarId};

impl Mechanics<'_> {
    /// Builds `a` and `b`, each from the same graph, and keeps the one whose outputs take
    /// fewer arithmetic operations (`a` on a tie); the other leaves no trace in the graph
    /// (not even names of values). Meant for small trees: the graph is copied once.
    pub fn cheaper(
        &mut self,
        a: impl Fn(&mut Self) -> Vec<ExprId>,
        b: impl Fn(&mut Self) -> Vec<ExprId>,
    ) -> Vec<ExprId> {
        let (g, world, tau) = (self.g.clone(), self.world.clone(), self.tau.clone());
        let first = a(self);
        let na = self.arithmetic(&first);
        // keep `a`'s graph aside while `b` builds on the one from before
        let with_a = (
            std::mem::replace(&mut self.g, g),
            std::mem::replace(&mut self.world, world),
            std::mem::replace(&mut self.tau, tau),
        );
        let second = b(self);
        if self.arithmetic(&second) < na {
            return second;
        }
        (self.g, self.world, self.tau) = with_a;
        first
    }

    /// The arithmetic operations (add, mul, div, neg) of the program computing `outputs`.
    pub fn arithmetic(&self, outputs: &[ExprId]) -> usize {
        // the mechanics' variables that are variables here: a pass run with rates or
        // accelerations set to zero (the gravity vector, the bias forces) has constants
        let ids = (self.q.iter().chain(&self.qd).chain(&self.qdd))
            .chain([&self.t])
            .chain(&self.tau);
        let inputs: Vec<VarId> = ids
            .filter_map(|&e| match self.g.node(e) {
                Node::Var(v) => Some(v),
                _ => None,
            })
            .collect();
        match self.g.lower("count", &inputs, outputs) {
            Ok(p) => OpCount::of(&p).arithmetic(),
            // every variable of the mechanics is an input
            Err(_) => usize::MAX,
        }
    }
}
