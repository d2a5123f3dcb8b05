//! Typed indices: a body, a coordinate, a point, a node of the joint tree.
//!
//! Each is a `u32` in a type of its own, so a body cannot be passed where a coordinate is
//! meant. They index the `Vec`s and slices they belong to directly (`model.bodies[b]`,
//! `tree.nodes[k]`); `Option<NodeId>` says "no node" where a sentinel index would have.

use std::fmt;
use std::ops::{Index, IndexMut};

macro_rules! typed_id {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(u32);

        impl $name {
            /// The id of the item at `index`.
            ///
            /// # Panics
            /// If `index` does not fit in 32 bits (no model holds 4 billion items: the
            /// file would be larger than any accepted input).
            pub fn new(index: usize) -> Self {
                $name(u32::try_from(index).expect(concat!(stringify!($name), " overflow")))
            }

            /// The position of the item in its list.
            pub fn index(self) -> usize {
                self.0 as usize
            }

            /// Every id of a list of `len` items, in order.
            pub fn all(len: usize) -> impl DoubleEndedIterator<Item = Self> + ExactSizeIterator {
                (0..len).map(Self::new)
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                self.0.fmt(f)
            }
        }

        impl<T> Index<$name> for [T] {
            type Output = T;
            fn index(&self, i: $name) -> &T {
                &self[i.index()]
            }
        }

        impl<T> IndexMut<$name> for [T] {
            fn index_mut(&mut self, i: $name) -> &mut T {
                &mut self[i.index()]
            }
        }

        impl<T> Index<$name> for Vec<T> {
            type Output = T;
            fn index(&self, i: $name) -> &T {
                &self[i.index()]
            }
        }

        impl<T> IndexMut<$name> for Vec<T> {
            fn index_mut(&mut self, i: $name) -> &mut T {
                &mut self[i.index()]
            }
        }
    };
}

typed_id!(
    /// A body of the model (`Model::bodies`), parents before children.
    BodyId
);
typed_id!(
    /// A coordinate of the model (`Model::coordinates`), in `[model] coordinates` order; its
    /// drive has the same index in `Model::drives`.
    CoordinateId
);
typed_id!(
    /// A named point of the model (`Model::points`).
    PointId
);
typed_id!(
    /// A node of the joint tree (`JointTree::nodes`): one joint and what moves with it.
    NodeId
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_index_their_lists() {
        let mut v = Vec::from(["a", "b", "c"]);
        let b = BodyId::new(1);
        assert_eq!(v[b], "b");
        v[b] = "x";
        assert_eq!(v[..][b], "x");
        assert_eq!(NodeId::all(3).map(NodeId::index).sum::<usize>(), 3);
        assert_eq!(CoordinateId::new(7).to_string(), "7");
    }
}
