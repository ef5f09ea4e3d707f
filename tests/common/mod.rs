//! Fixtures shared by the integration tests (kept out of the library's API).

pub mod rigs;
