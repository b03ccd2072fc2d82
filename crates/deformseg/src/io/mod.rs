//! Readers and writers of mesh files.

pub mod natural_order;
pub mod obj;
pub mod obj_sequence;
