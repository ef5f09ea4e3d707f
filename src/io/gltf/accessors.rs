//! Checked accessor reads: the type the attribute needs, data that fits its buffer view,
//! finite numbers; errors name the accessor and the 0-based element.

use super::GltfError;
use gltf::accessor::{DataType, Dimensions};

/// Checks that `accessor` holds `dimensions` of one of `types` and at least one element.
pub fn check_kind(
    accessor: &gltf::Accessor,
    types: &[DataType],
    dimensions: Dimensions,
    what: &str,
) -> Result<(), GltfError> {
    let bad = |message: String| GltfError::BadAccessor {
        accessor: accessor.index(),
        message,
    };
    if accessor.dimensions() != dimensions || !types.contains(&accessor.data_type()) {
        return Err(bad(format!(
            "{what} must be {dimensions:?} of {types:?}, this is {:?} of {:?}",
            accessor.dimensions(),
            accessor.data_type()
        )));
    }
    if accessor.count() == 0 {
        return Err(bad(format!("{what} has no elements")));
    }
    Ok(())
}

/// Collects an accessor's elements; `None` from the reader or a short read means its data
/// does not fit its buffer view.
pub fn collect<T>(
    accessor: &gltf::Accessor,
    items: Option<impl Iterator<Item = T>>,
    what: &str,
) -> Result<Vec<T>, GltfError> {
    let short = || GltfError::BadAccessor {
        accessor: accessor.index(),
        message: format!(
            "the data of {what} ({} elements) does not fit its buffer view",
            accessor.count()
        ),
    };
    let values: Vec<T> = items.ok_or_else(short)?.collect();
    if values.len() != accessor.count() {
        return Err(short());
    }
    Ok(values)
}

/// The first element (0-based) with a NaN or infinite component is an error.
pub fn check_finite<const N: usize>(
    accessor: &gltf::Accessor,
    values: &[[f32; N]],
    what: &str,
) -> Result<(), GltfError> {
    match values.iter().position(|v| v.iter().any(|x| !x.is_finite())) {
        Some(element) => Err(GltfError::BadAccessor {
            accessor: accessor.index(),
            message: format!("{what}: element {element} (0-based) is not a finite number"),
        }),
        None => Ok(()),
    }
}
