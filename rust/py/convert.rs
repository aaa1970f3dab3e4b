//! Conversions between Python values and the core's: numpy grids, `(x, y)` points,
//! and the arrays results come back as.

use crate::error::{Endpoint, Error};
use crate::grid::Grid;
use crate::lattice::Point;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::borrow::Cow;

/// The cells of a uint8 `[y, x]` array, row-major, borrowed when it is C-contiguous.
pub struct Cells<'a> {
    width: usize,
    height: usize,
    cells: Cow<'a, [u8]>,
}

impl<'a> Cells<'a> {
    /// The cells of `array`.
    pub fn of(array: &'a PyReadonlyArray2<'_, u8>) -> Cells<'a> {
        let view = array.as_array();
        let (height, width) = view.dim();
        let cells = match view.to_slice() {
            Some(slice) => Cow::Borrowed(slice),
            None => Cow::Owned(view.iter().copied().collect()),
        };
        Cells {
            width,
            height,
            cells,
        }
    }

    /// The checked map, with `cell_size` metres a cell when given.
    pub fn grid(&self, cell_size: Option<f64>) -> Result<Grid<'_>, Error> {
        let grid = Grid::new(self.width, self.height, &self.cells)?;
        match cell_size {
            Some(metres) => grid.with_cell_size(metres),
            None => Ok(grid),
        }
    }

    /// Columns and rows.
    pub fn shape(&self) -> (usize, usize) {
        (self.width, self.height)
    }
}

/// A Python `(x, y)` pair of ints as a point of `grid`: any int outside the map, however
/// large, is the endpoint's [`Error::OutOfBounds`] (whether the cell is free is the
/// planner's to say).
pub fn point(endpoint: Endpoint, value: &Bound<'_, PyAny>, grid: &Grid<'_>) -> PyResult<Point> {
    point_within(endpoint, value, (grid.width(), grid.height()))
}

/// [`point`] in a map of `(width, height)` cells.
pub fn point_within(
    endpoint: Endpoint,
    value: &Bound<'_, PyAny>,
    (width, height): (usize, usize),
) -> PyResult<Point> {
    let not_a_pair = || {
        PyTypeError::new_err(format!(
            "{endpoint} must be an (x, y) pair of integers, not {value}"
        ))
    };
    let (x, y): (Bound<'_, PyAny>, Bound<'_, PyAny>) = value.extract().map_err(|_| not_a_pair())?;
    let coordinate = |value: &Bound<'_, PyAny>| -> PyResult<i128> {
        match value.extract::<i128>() {
            Ok(number) => Ok(number),
            // Beyond 128 bits: far outside any map all the same.
            Err(_) if value.is_instance_of::<pyo3::types::PyInt>() => {
                Ok(if value.lt(0)? { i128::MIN } else { i128::MAX })
            }
            Err(_) => Err(not_a_pair()),
        }
    };
    let (x, y) = (coordinate(&x)?, coordinate(&y)?);
    let inside = |value: i128, size: usize| usize::try_from(value).ok().filter(|&v| v < size);
    match (inside(x, width), inside(y, height)) {
        (Some(column), Some(row)) => Ok((column, row)),
        _ => Err(Error::OutOfBounds {
            endpoint,
            x,
            y,
            width,
            height,
        }
        .into()),
    }
}

/// The start and the goal of a plan on `grid`, from their Python pairs.
pub fn endpoints(
    grid: &Grid<'_>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
) -> PyResult<(Point, Point)> {
    Ok((
        point(Endpoint::Start, start, grid)?,
        point(Endpoint::Goal, goal, grid)?,
    ))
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

/// The keyword arguments of a constructor, every one optional: unknown names refused.
pub struct Keywords<'py> {
    given: Option<Bound<'py, PyDict>>,
}

impl<'py> Keywords<'py> {
    pub fn new(given: Option<&Bound<'py, PyDict>>, known: &[&str], class: &str) -> PyResult<Self> {
        if let Some(given) = given {
            for key in given.keys() {
                let name: String = key.extract()?;
                if !known.contains(&name.as_str()) {
                    return Err(PyTypeError::new_err(format!(
                        "{class}() got an unexpected keyword argument {name:?}; the arguments are {}",
                        known.join(", ")
                    )));
                }
            }
        }
        Ok(Keywords {
            given: given.cloned(),
        })
    }

    /// The argument called `name`, if given and not `None`.
    pub fn get<T: for<'a> FromPyObject<'a, 'py>>(&self, name: &str) -> PyResult<Option<T>> {
        match &self.given {
            Some(given) => match given.get_item(name)? {
                Some(value) if !value.is_none() => Ok(Some(value.extract().map_err(Into::into)?)),
                _ => Ok(None),
            },
            None => Ok(None),
        }
    }
}
