//! The expression arena.

use std::collections::HashMap;

/// Index of a node in a [`Graph`]. Ids grow with creation, so a node's children always have
/// smaller ids than the node itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(pub u32);

/// Index of a variable (an input of generated functions: a coordinate, a rate, time ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VarId(pub u32);

/// Functions of one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// Arcsine.
    Asin,
    /// Arccosine.
    Acos,
    /// Arctangent.
    Atan,
    /// Square root.
    Sqrt,
    /// Square root of a squared length, which may touch zero (one-sided rates there).
    RootOfSquare,
    /// Exponential.
    Exp,
    /// Natural logarithm.
    Ln,
    /// Absolute value.
    Abs,
    /// Sign: −1, 0 or 1 (Coulomb friction).
    Sign,
}

impl Func {
    /// The method name in generated code and in model expressions.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Sqrt => "sqrt",
            Func::RootOfSquare => "root_of_square",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Abs => "abs",
            Func::Sign => "sign",
        }
    }

    /// Evaluates the function on a number, through the same [`kidym_runtime::Scalar`]
    /// methods that generated code calls.
    pub fn apply<S: kidym_runtime::Scalar>(self, x: S) -> S {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Sqrt => x.sqrt(),
            Func::RootOfSquare => x.root_of_square(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Abs => x.abs(),
            Func::Sign => x.sign(),
        }
    }
}

/// One node of the DAG. Operands of the commutative `Add` and `Mul` are stored in id order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant; the bits of a finite `f64` (−0 is stored as +0).
    Const(u64),
    /// A variable.
    Var(VarId),
    /// `a + b`.
    Add(ExprId, ExprId),
    /// `a − b`.
    Sub(ExprId, ExprId),
    /// `a · b`.
    Mul(ExprId, ExprId),
    /// `a / b`.
    Div(ExprId, ExprId),
    /// `−a`.
    Neg(ExprId),
    /// `f(a)`.
    Call(Func, ExprId),
    /// `atan2(y, x)`.
    Atan2(ExprId, ExprId),
    /// `a ^ b` for a non-integer constant or a symbolic exponent.
    Pow(ExprId, ExprId),
    /// `if c > 0 { a } else { b }` (on the value; a jet's derivatives follow the branch).
    Select(ExprId, ExprId, ExprId),
}

impl Node {
    /// The node's operands.
    pub fn children(&self) -> impl Iterator<Item = ExprId> {
        let (a, b, c) = match *self {
            Node::Const(_) | Node::Var(_) => (None, None, None),
            Node::Neg(a) | Node::Call(_, a) => (Some(a), None, None),
            Node::Add(a, b)
            | Node::Sub(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Atan2(a, b)
            | Node::Pow(a, b) => (Some(a), Some(b), None),
            Node::Select(c, a, b) => (Some(c), Some(a), Some(b)),
        };
        a.into_iter().chain(b).chain(c)
    }
}

/// The arena: nodes in a `Vec` (children before parents) and a map from node to id, so that
/// an equal node is never built twice — common subexpressions are shared by construction.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, ExprId>,
    var_names: Vec<String>,
    var_index: HashMap<String, VarId>,
    /// Names of values that have one in the mechanics (a body's angular velocity, a drive's
    /// value): the emitter calls their slots so. They change nothing else.
    names: HashMap<ExprId, String>,
}

// # Arena access
impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// The node behind an id.
    pub fn node(&self, id: ExprId) -> Node {
        self.nodes[id.0 as usize]
    }

    /// How many nodes the graph holds.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph is empty.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The id of an existing node equal to `node`, if any.
    pub fn find(&self, node: &Node) -> Option<ExprId> {
        self.index.get(node).copied()
    }

    /// Adds `node` as it is (no simplification), or returns the id of its equal.
    pub(crate) fn intern(&mut self, node: Node) -> ExprId {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = ExprId(u32::try_from(self.nodes.len()).expect("expression graph overflow"));
        debug_assert!(node.children().all(|c| c < id));
        self.nodes.push(node);
        self.index.insert(node, id);
        id
    }

    /// The value of a constant node.
    pub fn const_value(&self, id: ExprId) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// Whether `id` is the constant `v`.
    pub fn is_const(&self, id: ExprId, v: f64) -> bool {
        self.const_value(id) == Some(v)
    }
}

// # Names of values
impl Graph {
    /// Names the value `e` (for the generated code), unless it already has a name or is an
    /// input or a constant (those are named by their variable or printed as literals).
    pub fn name(&mut self, e: ExprId, name: impl Into<String>) {
        if !matches!(self.node(e), Node::Var(_) | Node::Const(_)) {
            self.names.entry(e).or_insert_with(|| name.into());
        }
    }

    /// Names the value `e`, replacing a name it had: for a function's results, which are
    /// what a reader looks for first.
    pub fn rename(&mut self, e: ExprId, name: impl Into<String>) {
        if !matches!(self.node(e), Node::Var(_) | Node::Const(_)) {
            self.names.insert(e, name.into());
        }
    }

    /// Names the components of a 3-vector `base_x`, `base_y`, `base_z`.
    pub fn name3(&mut self, v: [ExprId; 3], base: &str) {
        for (e, c) in v.into_iter().zip(["x", "y", "z"]) {
            self.name(e, format!("{base}_{c}"));
        }
    }

    /// The name of value `e`, if it has one.
    pub fn name_of(&self, e: ExprId) -> Option<&str> {
        self.names.get(&e).map(String::as_str)
    }
}

// # Variables
impl Graph {
    /// The variable named `name`, created on first use.
    pub fn var(&mut self, name: &str) -> ExprId {
        let v = match self.var_index.get(name) {
            Some(&v) => v,
            None => {
                let v = VarId(self.var_names.len() as u32);
                self.var_names.push(name.to_string());
                self.var_index.insert(name.to_string(), v);
                v
            }
        };
        self.intern(Node::Var(v))
    }

    /// The id of variable `name` if it was created.
    pub fn var_id(&self, name: &str) -> Option<VarId> {
        self.var_index.get(name).copied()
    }

    /// The name of a variable.
    pub fn var_name(&self, v: VarId) -> &str {
        &self.var_names[v.0 as usize]
    }

    /// Whether the expression depends on variable `v`.
    pub fn depends_on(&self, e: ExprId, v: VarId) -> bool {
        self.vars_of(e).contains(&v)
    }

    /// The variables an expression depends on, in id order.
    pub fn vars_of(&self, e: ExprId) -> Vec<VarId> {
        let mut seen = vec![false; e.0 as usize + 1];
        seen[e.0 as usize] = true;
        let mut out = Vec::new();
        for i in (0..=e.0 as usize).rev() {
            if !seen[i] {
                continue;
            }
            let node = self.nodes[i];
            if let Node::Var(v) = node {
                out.push(v);
            }
            for c in node.children() {
                seen[c.0 as usize] = true;
            }
        }
        out.sort();
        out
    }
}
