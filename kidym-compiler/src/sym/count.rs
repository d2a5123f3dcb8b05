//! Operation counts of a program.

use super::graph::Func;
use super::lower::{Op, Program};
use std::fmt;

/// How many operations of each kind a program performs per call.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Square roots.
    pub sqrt: usize,
    /// Trigonometric calls: `sin`, `cos`, `tan`, and one per fused `sin_cos`.
    pub trig: usize,
    /// Inverse trigonometric calls: `asin`, `acos`, `atan`, `atan2`.
    pub inverse_trig: usize,
    /// Other calls: `exp`, `ln`, `pow`, `abs`, `sign`.
    pub other: usize,
    /// Selections (`if c > 0 { a } else { b }`).
    pub select: usize,
}

impl OpCount {
    /// Counts the instructions of `program`.
    pub fn of(program: &Program) -> Self {
        let mut c = OpCount::default();
        for i in &program.instrs {
            match i.op {
                Op::Add | Op::Sub => c.add += 1,
                Op::Mul => c.mul += 1,
                Op::Div => c.div += 1,
                Op::Neg => c.neg += 1,
                Op::SinCos => c.trig += 1,
                Op::Atan2 => c.inverse_trig += 1,
                Op::Pow => c.other += 1,
                Op::Select => c.select += 1,
                Op::Call(f) => match f {
                    Func::Sin | Func::Cos | Func::Tan => c.trig += 1,
                    Func::Asin | Func::Acos | Func::Atan => c.inverse_trig += 1,
                    Func::Sqrt | Func::RootOfSquare => c.sqrt += 1,
                    Func::Exp | Func::Ln | Func::Abs | Func::Sign => c.other += 1,
                },
            }
        }
        c
    }

    /// Arithmetic operations: additions, multiplications, divisions and negations.
    pub fn arithmetic(&self) -> usize {
        self.add + self.mul + self.div + self.neg
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} arithmetic ({} add, {} mul, {} div, {} neg), {} sqrt, {} trig, {} inverse trig",
            self.arithmetic(),
            self.add,
            self.mul,
            self.div,
            self.neg,
            self.sqrt,
            self.trig,
            self.inverse_trig
        )?;
        if self.other > 0 {
            write!(f, ", {} other", self.other)?;
        }
        if self.select > 0 {
            write!(f, ", {} select", self.select)?;
        }
        Ok(())
    }
}
