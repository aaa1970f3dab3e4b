//! Python exceptions and the one mapping from [`crate::Error`].

use crate::error::Error;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::PyErr;

create_exception!(
    caplan,
    CaplanError,
    PyValueError,
    "Base class of caplan's errors."
);
create_exception!(
    caplan,
    InvalidMapError,
    CaplanError,
    "The map is empty, not 2-D, or holds a value that is not 0, 1 or 2."
);
create_exception!(
    caplan,
    EndpointError,
    CaplanError,
    "The start or the goal is outside the map or on a wall or obstacle."
);
create_exception!(
    caplan,
    ConvergenceError,
    CaplanError,
    "A fixed-point iteration did not converge."
);

impl From<Error> for PyErr {
    fn from(error: Error) -> PyErr {
        let message = error.to_string();
        match error {
            Error::EmptyMap | Error::ShapeMismatch { .. } | Error::BadCellValue { .. } => {
                InvalidMapError::new_err(message)
            }
            Error::OutOfBounds { .. } | Error::Blocked { .. } => EndpointError::new_err(message),
            Error::NoConvergence { .. } => ConvergenceError::new_err(message),
            Error::UnknownVariant { .. } | Error::InvalidParameter(_) => {
                PyValueError::new_err(message)
            }
        }
    }
}
