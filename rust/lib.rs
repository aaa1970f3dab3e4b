//! caplan: the cellular-automaton path planner of Nametala, Martins and Oliveira,
//! "A New Distance Diffusion Algorithm for a Path-Planning Model based on Cellular
//! Automata", and the earlier model it improves on (docs/model.md).
//!
//! The phases of the model each live in the module named after them:
//! [`rules::enlarge`] (OE/WE), [`rules::shade`] (ECR), [`diffusion`] (GDLS/GDDS),
//! [`route`], [`metrics`]. [`variant`] defines the variants and chains phases 1 and 2;
//! [`planner`] runs a whole plan, [`batch`] many pairs in parallel, [`trace`] records
//! frames for animations and [`astar`] is the optimal search to compare with.
//! Points are `(x, y)`: x the column, y the row, origin at the top-left cell.
//!
//! ```
//! use caplan::{plan, Grid, PlanOptions, Variant};
//! let cells = vec![0u8; 5 * 5];
//! let grid = Grid::new(5, 5, &cells).unwrap();
//! let result = plan(&grid, (0, 0), (4, 4), &PlanOptions::of(Variant::PathpD)).unwrap();
//! let route = result.route.unwrap();
//! assert_eq!(route.cells.first(), Some(&(0, 0)));
//! assert_eq!(route.cells.last(), Some(&(4, 4)));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod astar;
pub mod batch;
pub mod bits;
pub mod cancel;
pub mod costs;
pub mod diffusion;
pub mod direction;
pub mod dstar;
pub mod dynamic;
pub mod error;
pub mod grid;
pub mod lattice;
pub mod mapping;
pub mod metrics;
mod moves;
pub mod navigation;
pub mod options;
pub mod planner;
pub mod route;
pub mod rules;
pub mod state;
pub mod trace;
pub mod variant;

#[cfg(feature = "python")]
mod py;

pub use batch::{plan_many, preprocess, PlanSummary};
pub use bits::BitPlane;
pub use costs::Costs;
pub use diffusion::{diffuse_goal_distance, DistanceField};
pub use direction::Direction;
pub use dstar::DStarLite;
pub use dynamic::Planner;
pub use error::{Endpoint, Error};
pub use grid::Grid;
pub use lattice::{Lattice, Point};
pub use metrics::{measure, Metrics};
pub use options::{Diffusion, DiffusionOptions, PlanOptions};
pub use planner::{goal_distance, plan, Plan};
pub use route::{extract_route, Route};
pub use rules::{enlarge, shade_concave};
pub use state::CellState;
pub use variant::Variant;
