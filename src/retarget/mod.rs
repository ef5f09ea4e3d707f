//! Retargeting: cages for a template and a target built with the same options, embedded
//! geometry carried from one to the other with mean value coordinates, and the fit measured.

pub mod fit;
pub mod region;
