//! Conversions between numpy arrays and the core's row-major buffers.

use crate::error::Error;
use crate::lattice::Point;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use std::borrow::Cow;

/// The grid's cells row-major, borrowed when the array is C-contiguous.
pub fn grid_cells<'a>(grid: &'a PyReadonlyArray2<'_, u8>) -> (usize, usize, Cow<'a, [u8]>) {
    let view = grid.as_array();
    let (height, width) = view.dim();
    let cells = match view.to_slice() {
        Some(slice) => Cow::Borrowed(slice),
        None => Cow::Owned(view.iter().copied().collect()),
    };
    (width, height, cells)
}

/// A Python `(x, y)` pair as a point, out-of-range coordinates reported for `endpoint`.
pub fn point(
    endpoint: &'static str,
    (x, y): (i64, i64),
    width: usize,
    height: usize,
) -> Result<Point, Error> {
    match (usize::try_from(x), usize::try_from(y)) {
        (Ok(column), Ok(row)) => Ok((column, row)),
        _ => Err(Error::OutOfBounds {
            endpoint,
            x,
            y,
            width,
            height,
        }),
    }
}

/// A `[y, x]` array of a row-major buffer.
pub fn array_2d<'py, T: numpy::Element>(
    py: Python<'py>,
    width: usize,
    height: usize,
    values: Vec<T>,
) -> Bound<'py, PyArray2<T>> {
    Array2::from_shape_vec((height, width), values)
        .expect("buffer holds width x height values")
        .into_pyarray(py)
}

/// An `(N, 2)` int32 array of `(x, y)` rows.
pub fn points_array<'py>(py: Python<'py>, points: &[Point]) -> Bound<'py, PyArray2<i32>> {
    let flat: Vec<i32> = points
        .iter()
        .flat_map(|&(x, y)| [x as i32, y as i32])
        .collect();
    Array2::from_shape_vec((points.len(), 2), flat)
        .expect("two coordinates per point")
        .into_pyarray(py)
}
