//! Readers and writers of mesh files and deforming-mesh containers.
//!
//! Each format has its own module with `read(impl Read)` doing the work and `open(path)`
//! wrapping it; [`input::open`] picks the reader for any input by extension or content.

pub mod alembic;
pub mod anime;
pub mod byte_source;
pub mod decimal;
pub mod excerpt;
pub mod gltf;
pub mod hdf5;
pub mod input;
pub mod input_info;
pub mod location;
pub mod mdd;
pub mod mesh_file;
pub mod mesh_files;
pub mod natural_order;
pub mod npy;
pub mod npz;
pub mod obj;
pub mod object_path;
pub mod off;
pub mod pc2;
pub mod ply;
pub mod point_cache;
pub mod stl;
pub mod summary;
pub mod usd;
