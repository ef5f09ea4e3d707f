//! Fit measurement between surfaces, as in the paper's Table 2: Metro-style sampled
//! distances (Cignoni, Rocchini and Scopigno 1998), ground-truth per-vertex error for meshes
//! of shared topology, and the share of points inside a closed surface.
//!
//! Everything runs in parallel with rayon and gives bit-identical results on any thread
//! count: per-point values are written by index, and sums are taken over fixed chunks of
//! [`POINTS_PER_CHUNK`] values whose partial results are then added in chunk order.

mod distance;
mod inside;
mod sampling;

pub use distance::{
    distances_to_surface, one_sided_distance, per_vertex_error, two_sided_distance, SampledSurface,
    TwoSidedDistance,
};
pub use inside::{inside_fraction, points_inside, points_inside_skin};
pub use sampling::{sample_points, sample_surface, samples_on_faces, SampleDensity, SurfaceSample};

use crate::progress::Cancelled;
use crate::raycast::RaycastError;
use rayon::prelude::*;

/// Values per parallel work item in reductions; fixed so sums do not depend on thread count.
pub(crate) const POINTS_PER_CHUNK: usize = 4096;

/// What is wrong with the input of a metric.
#[derive(Debug, Clone, PartialEq)]
pub enum MetricsError {
    /// The mesh to sample or measure against is invalid.
    Mesh(RaycastError),
    /// A filter must hold one flag per point.
    FilterLength { expected: usize, found: usize },
    /// Per-vertex error needs two point sets of the same length.
    LengthMismatch { first: usize, second: usize },
    /// A point has a NaN or infinite coordinate.
    NonFinitePoint { index: usize, position: [f64; 3] },
    /// A distance handed to [`DistanceStats::from_distances`] is negative, NaN or infinite.
    InvalidDistance { index: usize, value: f64 },
    /// Samples per area must be finite and not negative.
    InvalidDensity { samples_per_area: f64 },
    /// A sample lies on a face the per-face mask does not cover.
    SampleFaceOutsideMask {
        sample: usize,
        face: u32,
        mask_length: usize,
    },
    /// The progress callback cancelled the measurement.
    Cancelled,
}

impl std::fmt::Display for MetricsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MetricsError::Mesh(error) => write!(f, "{error}"),
            MetricsError::FilterLength { expected, found } => {
                write!(f, "the filter has {found} flags but there are {expected} points")
            }
            MetricsError::LengthMismatch { first, second } => write!(
                f,
                "per-vertex error needs the same number of vertices on both sides, got {first} and {second}"
            ),
            MetricsError::NonFinitePoint { index, position } => {
                write!(f, "point {index} has a non-finite position {position:?}")
            }
            MetricsError::InvalidDistance { index, value } => {
                write!(f, "distance {index} is {value}, not a finite non-negative number")
            }
            MetricsError::InvalidDensity { samples_per_area } => {
                write!(f, "{samples_per_area} samples per unit area is not a finite non-negative density")
            }
            MetricsError::SampleFaceOutsideMask { sample, face, mask_length } => {
                write!(
                    f,
                    "sample {sample} lies on face {face}, but the face mask has only {mask_length} entries"
                )
            }
            MetricsError::Cancelled => write!(f, "{Cancelled}"),
        }
    }
}

impl std::error::Error for MetricsError {}

impl From<RaycastError> for MetricsError {
    fn from(error: RaycastError) -> Self {
        MetricsError::Mesh(error)
    }
}

impl From<Cancelled> for MetricsError {
    fn from(_: Cancelled) -> Self {
        MetricsError::Cancelled
    }
}

/// Summary of a set of distances, each counting with the same weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DistanceStats {
    /// Number of distances counted (after the filter).
    pub count: usize,
    pub mean: f64,
    /// Root mean square.
    pub rms: f64,
    /// Population variance: mean squared deviation from `mean`.
    pub variance: f64,
    pub max: f64,
}

impl DistanceStats {
    /// Statistics with no distances: every field is zero.
    pub const EMPTY: DistanceStats = DistanceStats {
        count: 0,
        mean: 0.0,
        rms: 0.0,
        variance: 0.0,
        max: 0.0,
    };

    /// Statistics of the `distances` whose `filter` flag is true (all when `None`). Each
    /// must be finite and non-negative. No distance counted gives [`DistanceStats::EMPTY`].
    pub fn from_distances(
        distances: &[f64],
        filter: Option<&[bool]>,
    ) -> Result<DistanceStats, MetricsError> {
        check_filter(filter, distances.len())?;
        if let Some(index) =
            (0..distances.len()).find(|&i| counts(filter, i) && !is_valid_distance(distances[i]))
        {
            return Err(MetricsError::InvalidDistance {
                index,
                value: distances[index],
            });
        }
        let sums = chunked_sums(distances, filter, |d| [1.0, d, d * d]);
        let count = sums[0] as usize;
        if count == 0 {
            return Ok(DistanceStats::EMPTY);
        }
        let mean = sums[1] / sums[0];
        let deviation = chunked_sums(distances, filter, |d| [(d - mean) * (d - mean), 0.0, 0.0])[0];
        let max = (0..distances.len())
            .filter(|&i| counts(filter, i))
            .map(|i| distances[i])
            .fold(0.0, f64::max);
        Ok(DistanceStats {
            count,
            mean,
            rms: (sums[2] / sums[0]).sqrt(),
            variance: deviation / sums[0],
            max,
        })
    }

    /// The same statistics with distances in percent of `diagonal` (e.g. the bounding-box
    /// diagonal of the target): mean, rms and max times `100 / diagonal`, variance times its square.
    pub fn in_percent_of(&self, diagonal: f64) -> DistanceStats {
        let factor = 100.0 / diagonal;
        DistanceStats {
            count: self.count,
            mean: self.mean * factor,
            rms: self.rms * factor,
            variance: self.variance * factor * factor,
            max: self.max * factor,
        }
    }
}

fn is_valid_distance(d: f64) -> bool {
    d.is_finite() && d >= 0.0
}

/// True when value `index` is counted under `filter`.
fn counts(filter: Option<&[bool]>, index: usize) -> bool {
    filter.is_none_or(|flags| flags[index])
}

fn check_filter(filter: Option<&[bool]>, expected: usize) -> Result<(), MetricsError> {
    match filter {
        Some(flags) if flags.len() != expected => Err(MetricsError::FilterLength {
            expected,
            found: flags.len(),
        }),
        _ => Ok(()),
    }
}

/// Sums of `terms(value)` over the counted values: each fixed chunk in parallel, then the
/// chunk partials in chunk order, so the bits do not depend on the thread count.
fn chunked_sums(
    values: &[f64],
    filter: Option<&[bool]>,
    terms: impl Fn(f64) -> [f64; 3] + Sync,
) -> [f64; 3] {
    let partials: Vec<[f64; 3]> = values
        .par_chunks(POINTS_PER_CHUNK)
        .enumerate()
        .map(|(chunk, chunk_values)| {
            let mut sum = [0.0; 3];
            for (offset, &value) in chunk_values.iter().enumerate() {
                if counts(filter, chunk * POINTS_PER_CHUNK + offset) {
                    let term = terms(value);
                    (0..3).for_each(|k| sum[k] += term[k]);
                }
            }
            sum
        })
        .collect();
    partials.iter().fold([0.0; 3], |total, part| {
        [total[0] + part[0], total[1] + part[1], total[2] + part[2]]
    })
}

#[cfg(test)]
mod tests;
