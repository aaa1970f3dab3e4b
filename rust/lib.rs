//! caplan: the cellular-automaton path planner of Nametala, Martins and Oliveira,
//! "A New Distance Diffusion Algorithm for a Path-Planning Model based on Cellular
//! Automata", and the earlier model it improves on.
//!
//! The phases of the model each live in the module named after them:
//! [`rules::enlarge`] (OE/WE), [`rules::shade`] (ECR), [`diffusion`] (GDLS/GDDS),
//! [`route`], [`metrics`]; [`planner`] chains them for a [`Variant`], [`batch`] plans
//! many pairs in parallel and [`trace`] records frames for animations.
//! Points are `(x, y)`: x the column, y the row, origin at the top-left cell.
//!
//! ```
//! use caplan::{plan, PlanOptions, Variant};
//! let cells = vec![0u8; 5 * 5];
//! let result = plan(5, 5, &cells, (0, 0), (4, 4), Variant::PathpD, &PlanOptions::default()).unwrap();
//! let route = result.route.unwrap();
//! assert_eq!(route.cells.first(), Some(&(0, 0)));
//! assert_eq!(route.cells.last(), Some(&(4, 4)));
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod astar;
pub mod batch;
pub mod bits;
pub mod diffusion;
pub mod error;
pub mod lattice;
pub mod mapping;
pub mod metrics;
pub mod navigation;
pub mod planner;
pub mod route;
pub mod rules;
pub mod trace;

#[cfg(feature = "python")]
mod py;

pub use batch::{plan_many, preprocess, PlanSummary};
pub use diffusion::{diffuse_goal_distance, DiffusionOptions, DistanceField};
pub use error::Error;
pub use lattice::{BitPlane, CellState, Lattice, Point};
pub use metrics::{measure, Metrics};
pub use planner::{plan, Plan, PlanOptions, Variant};
pub use route::{extract_route, Route};
pub use rules::{enlarge, shade_concave};
