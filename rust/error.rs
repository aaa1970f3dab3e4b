//! The crate's error type. No route is not an error: it is `Option<Route>`.

use thiserror::Error;

/// Everything bad input can cause; nothing input can do panics instead.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// The map has no cells.
    #[error("the map is empty (it has no cells)")]
    EmptyMap,
    /// The cell buffer does not hold width × height cells.
    #[error("the map holds {cells} cells, not {width} x {height}")]
    ShapeMismatch {
        /// Columns.
        width: usize,
        /// Rows.
        height: usize,
        /// Cells given.
        cells: usize,
    },
    /// A map cell holds a value that is not a state code.
    #[error(
        "cell ({x}, {y}) holds {value}; a map cell must be 0 (free), 1 (wall) or 2 (obstacle)"
    )]
    BadCellValue {
        /// Column.
        x: usize,
        /// Row.
        y: usize,
        /// The value found.
        value: i64,
    },
    /// An endpoint lies outside the lattice.
    #[error("{endpoint} ({x}, {y}) is outside the {width} x {height} map")]
    OutOfBounds {
        /// `start` or `goal`.
        endpoint: &'static str,
        /// Column asked for.
        x: i64,
        /// Row asked for.
        y: i64,
        /// Columns of the map.
        width: usize,
        /// Rows of the map.
        height: usize,
    },
    /// An endpoint lies on a wall or an obstacle.
    #[error("{endpoint} ({x}, {y}) is on {state} cell")]
    Blocked {
        /// `start` or `goal`.
        endpoint: &'static str,
        /// Column.
        x: usize,
        /// Row.
        y: usize,
        /// `a wall` or `an obstacle`.
        state: &'static str,
    },
    /// A fixed-point iteration exceeded its cap.
    #[error("the rule did not converge within {iterations} iterations")]
    NoConvergence {
        /// Iterations run.
        iterations: usize,
    },
    /// A variant name that is not one of the variants or their aliases.
    #[error("unknown variant {name:?}; valid variants: {valid}")]
    UnknownVariant {
        /// The name given.
        name: String,
        /// The valid names, comma-separated.
        valid: String,
    },
    /// A parameter out of its range (a cost that is not positive and finite, …).
    #[error("{0}")]
    InvalidParameter(String),
}
