//! Finding things in space: a BVH over triangles, exact contacts between them, and union-find.

pub mod bvh;
pub mod contact;
pub(crate) mod union_find;
