//! cagecast: skeleton-driven deformation cages for humanoid characters.
//!
//! Data flows one way: skin polygons become a validated [`mesh::Mesh`], joints become a
//! [`skeleton::Skeleton`] and its cage skeleton, the two give a [`cage::Cage`], and mean
//! value coordinates carry embedded geometry from a template cage into a target cage.

pub mod progress;
pub mod io;
pub mod sphere;
