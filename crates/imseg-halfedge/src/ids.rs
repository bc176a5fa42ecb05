//! Index newtypes for mesh elements.
//!
//! Every element of a [`crate::HalfedgeMesh`] is named by a dense `u32` index wrapped in its own
//! type, so a vertex index can never be passed where a face index is expected. Per-element data
//! lives in plain vectors indexed by `id.idx()`. Ids print as `v12`, `h40`, `e7`, `f3`, the form
//! used in every error message.

use std::fmt;

macro_rules! define_id {
    ($(#[$doc:meta])* $name:ident, $prefix:literal) => {
        $(#[$doc])*
        #[repr(transparent)]
        #[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
        pub struct $name(pub u32);

        impl $name {
            /// Wraps a `usize` index.
            ///
            /// # Panics
            /// If `i` does not fit in `u32` (a caller bug: meshes are limited to 2³² − 1 elements).
            #[inline]
            #[must_use]
            pub fn new(i: usize) -> Self {
                Self(u32::try_from(i).expect(concat!(stringify!($name), " index overflows u32")))
            }

            /// The index as `usize`, for indexing per-element vectors.
            #[inline]
            #[must_use]
            pub fn idx(self) -> usize {
                self.0 as usize
            }
        }

        impl fmt::Debug for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, concat!($prefix, "{}"), self.0)
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, concat!($prefix, "{}"), self.0)
            }
        }

        impl From<$name> for usize {
            #[inline]
            fn from(id: $name) -> usize {
                id.idx()
            }
        }
    };
}

define_id!(
    /// A vertex of a mesh, printed `v12`.
    VertexId,
    "v"
);
define_id!(
    /// A halfedge (an oriented edge side), printed `h40`. The twin of `h` is `h ^ 1`.
    HalfedgeId,
    "h"
);
define_id!(
    /// An undirected edge, printed `e7`. Edge `e` owns halfedges `2e` and `2e + 1`.
    EdgeId,
    "e"
);
define_id!(
    /// A triangular face, printed `f3`.
    FaceId,
    "f"
);

impl HalfedgeId {
    /// The opposite halfedge of the same edge (implicit twins: `h ^ 1`).
    #[inline]
    #[must_use]
    pub fn twin(self) -> Self {
        Self(self.0 ^ 1)
    }

    /// The undirected edge this halfedge belongs to.
    #[inline]
    #[must_use]
    pub fn edge(self) -> EdgeId {
        EdgeId(self.0 >> 1)
    }
}

impl EdgeId {
    /// The halfedge `2e`, one of the two sides of this edge.
    #[inline]
    #[must_use]
    pub fn halfedge(self) -> HalfedgeId {
        HalfedgeId(self.0 << 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_print_with_prefix() {
        assert_eq!(VertexId(12).to_string(), "v12");
        assert_eq!(format!("{:?}", FaceId(3)), "f3");
        assert_eq!(HalfedgeId(40).to_string(), "h40");
        assert_eq!(EdgeId(7).to_string(), "e7");
    }

    #[test]
    fn twins_and_edges_are_consistent() {
        let h = HalfedgeId(9);
        assert_eq!(h.twin(), HalfedgeId(8));
        assert_eq!(h.twin().twin(), h);
        assert_eq!(h.edge(), EdgeId(4));
        assert_eq!(h.edge().halfedge(), HalfedgeId(8));
    }
}
