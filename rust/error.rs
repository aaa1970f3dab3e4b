//! The crate's error type. No route is not an error: it is `Option<Route>`.

use crate::state::CellState;
use std::fmt;
use thiserror::Error;

/// Which endpoint of a plan an error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Endpoint {
    /// The robot's cell.
    Start,
    /// The target cell.
    Goal,
}

impl fmt::Display for Endpoint {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        formatter.write_str(match self {
            Endpoint::Start => "start",
            Endpoint::Goal => "goal",
        })
    }
}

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
        /// The endpoint.
        endpoint: Endpoint,
        /// Column asked for.
        x: i128,
        /// Row asked for.
        y: i128,
        /// Columns of the map.
        width: usize,
        /// Rows of the map.
        height: usize,
    },
    /// An endpoint lies on a wall or an obstacle.
    #[error("{endpoint} ({x}, {y}) is on {} cell", article(*state))]
    Blocked {
        /// The endpoint.
        endpoint: Endpoint,
        /// Column.
        x: usize,
        /// Row.
        y: usize,
        /// The blocked state of the cell.
        state: CellState,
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
    Parameter(String),
    /// The caller cancelled the computation ([`crate::cancel`]).
    #[error("the computation was cancelled")]
    Cancelled,
}

/// `a wall`, `an obstacle`, … for messages.
fn article(state: CellState) -> &'static str {
    match state {
        CellState::Wall => "a wall",
        CellState::Obstacle => "an obstacle",
        CellState::VirtualWall => "a virtual wall",
        CellState::VirtualObstacle => "a virtual obstacle",
        CellState::Shaded => "a shaded",
        CellState::Free | CellState::Start | CellState::Goal => "a free",
    }
}
