//! Python exceptions and the one mapping from [`crate::Error`].

use crate::error::Error;
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyValueError};
use pyo3::PyErr;

create_exception!(
    caplan,
    CaplanError,
    PyValueError,
    "Base class of caplan's errors (a ValueError)."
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
    ParameterError,
    CaplanError,
    "An option out of its range: an unknown variant, a cost that is not positive and \
     finite, a negative number of steps, …"
);

impl From<Error> for PyErr {
    fn from(error: Error) -> PyErr {
        let message = error.to_string();
        match error {
            Error::EmptyMap | Error::ShapeMismatch { .. } | Error::BadCellValue { .. } => {
                InvalidMapError::new_err(message)
            }
            Error::OutOfBounds { .. } | Error::Blocked { .. } => EndpointError::new_err(message),
            Error::UnknownVariant { .. } | Error::Parameter(_) => ParameterError::new_err(message),
            Error::Cancelled => PyKeyboardInterrupt::new_err(message),
        }
    }
}
