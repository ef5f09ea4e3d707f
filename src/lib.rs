//! cagecast: skeleton-driven deformation cages for humanoid characters.
//!
//! Data flows one way: skin polygons become a validated [`mesh::Mesh`], joints become a
//! [`skeleton::Skeleton`] and its [`skeleton::CageSkeleton`], the two give a [`cage::Cage`],
//! and mean value coordinates carry embedded geometry from a template cage into a target cage.
//! The C ABI lives in [`ffi`] and is described by `include/cagecast.h`.

pub mod cage;
pub mod envelope;
pub mod error;
pub mod ffi;
pub mod io;
pub mod mesh;
pub mod metrics;
pub mod mvc;
pub mod prepare;
pub mod progress;
mod random;
pub mod raycast;
pub mod repair;
pub mod retarget;
pub mod skeleton;
pub mod sphere;

pub use error::Error;

#[cfg(test)]
mod test_meshes;
#[cfg(test)]
extern crate self as cagecast;
#[cfg(test)]
#[path = "../tests/common/sample_data.rs"]
mod sample_data;
