//! Navigation with replanning (docs/model.md §9): a simulated differential-drive robot drives
//! the planned route, and every N moves an overhead camera locates it on the grid and
//! the route is planned again from its actual cell.
//!
//! This is the experiment of the paper's Webots section, made reproducible without
//! Webots: an e-puck ([`Robot::EPUCK`]) with wheel-encoder odometry ([`robot`]), the
//! paper's rotate-then-drive controller ([`controller`]), a seeded error model
//! ([`noise`]) and a world where the robot's disc collides with the map's real walls
//! and obstacles ([`world`]). [`simulate`] runs one seed, [`simulate_many`] several in
//! parallel.
//!
//! Poses are in the map frame (metres, x along the columns, y along the rows, origin at
//! the map's top-left corner, θ from +x towards +y; see [`robot`]). Cells are `(x, y)`.
//!
//! ```
//! use caplan::navigation::{simulate, Noise, Options, Outcome};
//! use caplan::Grid;
//! // A 12 x 8 room of 7 cm cells with a wall border.
//! let (width, height) = (12, 8);
//! let cells: Vec<u8> = (0..width * height)
//!     .map(|i| {
//!         let (x, y) = (i % width, i / width);
//!         u8::from(x == 0 || y == 0 || x == width - 1 || y == height - 1)
//!     })
//!     .collect();
//! let grid = Grid::new(width, height, &cells).unwrap().with_cell_size(0.07).unwrap();
//! let options = Options { noise: Noise::NONE, ..Options::default() };
//! let run = simulate(&grid, (2, 2), (9, 5), &options).unwrap();
//! assert_eq!(run.outcome, Outcome::Reached);
//! assert!(run.summary.final_error < 0.001);
//! ```

pub mod controller;
pub mod movers;
pub mod navigator;
pub mod noise;
pub mod record;
pub mod robot;
mod simulation;
pub mod world;

pub use controller::{Command, Controller, Driver, Phase, Step};
pub use movers::Mover;
pub use navigator::{Action, Finish, Navigator};
pub use noise::{Noise, Rng, Slip, Streams};
pub use record::{Contact, Fix, Outcome, PlanRecord, Run, Sample, Summary, TrueWheels};
pub use robot::{arc_step, wrap_angle, Pose, Robot};
pub use world::{solid_boxes, ContactMode, Overlap, World};

use crate::error::Error;
use crate::grid::Grid;
use crate::lattice::Point;
use crate::options::PlanOptions;
use rayon::prelude::*;
use simulation::Simulation;

/// Everything a run needs besides the map and its endpoints.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The planner's options, the variant's among them: every plan and replan uses them.
    pub plan: PlanOptions,
    /// The robot's nominal constants (the odometry's and the controller's).
    pub robot: Robot,
    /// The error model.
    pub noise: Noise,
    /// The controller.
    pub controller: Controller,
    /// What a move into a wall or obstacle does.
    pub contact: ContactMode,
    /// Seed of the error model's draws.
    pub seed: u64,
    /// Simulated seconds after which the run gives up.
    pub max_time: f64,
    /// A route to follow instead of planning one (first cell the start, last the goal;
    /// consecutive cells need not be neighbours). Nothing is replanned then.
    pub route: Option<Vec<Point>>,
    /// The robot's initial heading, radians; `None` faces the route's first move.
    pub heading: Option<f64>,
    /// Disturbances injected at known times.
    pub slips: Vec<Slip>,
    /// Moving obstacles of the world: the camera shows them to the planner at each
    /// fix, and the robot's disc collides with them.
    pub movers: Vec<Mover>,
    /// Walkers of a person's size added to them, seeded by the run's seed
    /// ([`movers::people`]).
    pub people: usize,
    /// How the robot waits when obstacles move and no route is left.
    pub waiting: Waiting,
}

/// How long a robot without a route waits among moving obstacles: it stands still and
/// the camera looks again every `interval` seconds; after `timeout` seconds without a
/// route the run ends blocked. On a map whose obstacles do not move, no route ends the
/// run at once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waiting {
    /// Seconds between two looks of the camera.
    pub interval: f64,
    /// Seconds without a route before the run ends.
    pub timeout: f64,
}

impl Default for Waiting {
    /// A look every half second, blocked after 30 s.
    fn default() -> Self {
        Waiting {
            interval: 0.5,
            timeout: 30.0,
        }
    }
}

impl Default for Options {
    /// PATHP+D+S, the e-puck, the `medium` error model, the paper's controller
    /// replanning every 5 moves, sliding contacts, seed 0, at most 30 simulated minutes.
    fn default() -> Self {
        Options {
            plan: PlanOptions::default(),
            robot: Robot::EPUCK,
            noise: Noise::MEDIUM,
            controller: Controller::default(),
            contact: ContactMode::Slide,
            seed: 0,
            max_time: 1800.0,
            route: None,
            heading: None,
            slips: Vec::new(),
            movers: Vec::new(),
            people: 0,
            waiting: Waiting::default(),
        }
    }
}

impl Options {
    /// Whether anything in the world moves.
    pub fn moving(&self) -> bool {
        !self.movers.is_empty() || self.people > 0
    }
}

/// Drives the robot from `start` to `goal` on `grid` (its cell size in metres is the
/// world's) and records the run.
///
/// # Errors
/// Those of [`Navigator::new`] for the map, endpoints, robot, controller and route,
/// and [`Error::Parameter`] for a bad noise model, time limit or slip. A plan that
/// finds no route is not an error: the run ends with [`Outcome::NoRoute`].
pub fn simulate(
    grid: &Grid<'_>,
    start: Point,
    goal: Point,
    options: &Options,
) -> Result<Run, Error> {
    simulate_keeping(grid, (start, goal), options, MAX_SAMPLES)
}

/// The most samples a run keeps (its trajectory is thinned evenly beyond).
pub const MAX_SAMPLES: usize = 1 << 16;

/// The most samples the runs of one [`simulate_many`] keep together; each keeps at
/// least [`MIN_SAMPLES`].
pub const MAX_TOTAL_SAMPLES: usize = 1 << 26;

/// The fewest samples a run of [`simulate_many`] keeps before thinning.
pub const MIN_SAMPLES: usize = 1 << 12;

/// The most control periods a run may last (`max_time` over the control period).
pub const MAX_PERIODS: f64 = 1e8;

/// [`simulate`] keeping at most `samples` samples.
fn simulate_keeping(
    grid: &Grid<'_>,
    (start, goal): (Point, Point),
    options: &Options,
    samples: usize,
) -> Result<Run, Error> {
    validate(options)?;
    let navigator = Navigator::new(grid, start, goal, options)?;
    let movers = movers_of(grid, (start, goal), options)?;
    let mut simulation = Simulation::new(grid, goal, options, (navigator, movers), samples);
    let outcome = simulation.run()?;
    Ok(simulation.finish(outcome))
}

/// [`simulate`] once per seed, in parallel; runs in the order of `seeds`.
///
/// # Errors
/// Those of [`simulate`].
pub fn simulate_many(
    grid: &Grid<'_>,
    start: Point,
    goal: Point,
    options: &Options,
    seeds: &[u64],
) -> Result<Vec<Run>, Error> {
    validate(options)?;
    // Checks the map, endpoints, obstacles and the rest once, before any run.
    Navigator::new(grid, start, goal, options)?;
    movers_of(grid, (start, goal), options)?;
    let token = crate::cancel::current();
    let samples = (MAX_TOTAL_SAMPLES / seeds.len().max(1)).clamp(MIN_SAMPLES, MAX_SAMPLES);
    seeds
        .par_iter()
        .map(|&seed| {
            let options = Options {
                seed,
                ..options.clone()
            };
            crate::cancel::within(token.as_ref(), || {
                simulate_keeping(grid, (start, goal), &options, samples)
            })
        })
        .collect()
}

/// The moving obstacles of a run: those of `options`, checked on the map, then its
/// walkers, seeded by its seed.
///
/// # Errors
/// [`Error::Parameter`] for a moving obstacle that does not fit the map, or walkers
/// on a map where no person fits.
fn movers_of(
    grid: &Grid<'_>,
    ends: (Point, Point),
    options: &Options,
) -> Result<Vec<Mover>, Error> {
    for (index, mover) in options.movers.iter().enumerate() {
        mover.validate(index + 1, Some((grid.width(), grid.height())))?;
    }
    let walkers = movers::people(grid, options.people, options.seed, &[ends.0, ends.1])?;
    Ok(options.movers.iter().cloned().chain(walkers).collect())
}

/// Checks what the navigator does not: the error model, the time limit, the slips.
fn validate(options: &Options) -> Result<(), Error> {
    options.noise.validate()?;
    if !(options.max_time.is_finite() && options.max_time > 0.0) {
        return Err(Error::Parameter(format!(
            "the time limit must be a positive finite number of seconds, not {}",
            options.max_time
        )));
    }
    let periods = options.max_time / options.controller.control_period;
    if options.controller.control_period > 0.0 && periods > MAX_PERIODS {
        return Err(Error::Parameter(format!(
            "a time limit of {} s is {periods:.3e} control periods, over the limit of \
             {MAX_PERIODS:.0e}; give a shorter time limit (--max-time)",
            options.max_time
        )));
    }
    for waited in [options.waiting.interval, options.waiting.timeout] {
        if !(waited.is_finite() && waited > 0.0) {
            return Err(Error::Parameter(format!(
                "waiting times must be positive finite numbers of seconds, not {waited}"
            )));
        }
    }
    for slip in &options.slips {
        if ![slip.time, slip.dx, slip.dy, slip.dtheta]
            .iter()
            .all(|value| value.is_finite())
        {
            return Err(Error::Parameter(format!(
                "an injected slip must hold finite numbers, not {slip:?}"
            )));
        }
    }
    Ok(())
}

/// The centre of cell `(x, y)`, metres.
pub(crate) fn centre(cell: Point, size: f64) -> (f64, f64) {
    ((cell.0 as f64 + 0.5) * size, (cell.1 as f64 + 0.5) * size)
}

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_moving;
