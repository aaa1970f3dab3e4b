//! Dynamic maps: a [`Planner`] keeps the lattice of phases 1 and 2 and the goal
//! distance of one goal, and repairs them locally when map cells change, so that a plan
//! from any start equals the whole plan on the current map.
//!
//! - `lattice`: phases 1 and 2 kept up to date, change group by change group
//!   (`enlarge` within `inflate` cells, `shade` in a region grown until it holds).
//! - `field`: the goal distance in the exact wave's ticks, repaired by a raise and a
//!   lower wave (`queue` keeps their cells in tick order).
//! - [`update`]: what the last change and plan did.
//!
//! A plan reads the kept field when the diffusion is exact with a wave clock
//! (`planning`); a start on a cell the goal-only lattice blocks is pinned for the
//! plan, lattice and field repaired around it and back. Otherwise it computes what
//! depends on the start for that call: the literal and stop-at-start diffusions stop
//! at the start, costs without a wave clock are diffused once per change, and dropping
//! the shading needs the field of the enlarged lattice (docs/model.md §3).
//! [`update::Update::plan`] says which.

pub(crate) mod changes;
mod enlarge;
mod field;
pub(crate) mod lattice;
mod planning;
mod queue;
mod reach;
mod shade;
mod steps;
pub mod update;
pub(crate) mod window;

#[cfg(test)]
pub(crate) mod tests;

use crate::costs::Costs;
use crate::diffusion::{diffuse_goal_distance, tick_ratio, DistanceField};
use crate::error::{Endpoint, Error};
use crate::grid::Grid;
use crate::lattice::{Lattice, Point};
use crate::metrics::Metrics;
use crate::options::{Diffusion, PlanOptions};
use crate::route::Route;
pub(crate) use changes::{check_goal_stays_free, checked_changes, differences, free_cell};
use field::TickField;
use lattice::{DynamicLattice, LatticeRepair};
use std::time::Instant;
use update::{Change, Method, PhaseUpdate, Update};
use window::Pins;

/// Runs `work` shielded from cancellation: a change of a kept lattice and field is
/// made whole, so the kernels it runs must not stop halfway (they stop early, leaving
/// their result partial, when the current call is cancelled).
pub(crate) fn shielded<R>(work: impl FnOnce() -> R) -> R {
    crate::cancel::Token::new().scope(work)
}

/// How the planner keeps its goal distance.
#[derive(Clone)]
enum Field {
    /// Exact with a wave clock: in ticks, repaired at every change.
    Ticks(Box<TickField>),
    /// Exact with other costs: diffused at the first plan after a change.
    Cached(Option<DistanceField>),
    /// Literal or stop-at-start: diffused for each plan, since it stops at the start.
    PerPlan,
}

/// A route alone, without the field and lattice a [`crate::Plan`] copies.
#[derive(Clone, Debug, PartialEq)]
pub struct RouteResult {
    /// The route, or `None` when the start has no goal distance.
    pub route: Option<Route>,
    /// Its metrics.
    pub metrics: Option<Metrics>,
    /// The shading was dropped (docs/model.md §3).
    pub shading_dropped: bool,
}

/// A planner for one goal on a map that changes: `plan(start)` equals
/// [`crate::plan`]`(map, start, goal, options)` on the current map, route, metrics, goal
/// distance, lattice and step counts alike, after any sequence of changes.
///
/// ```
/// use caplan::dynamic::Planner;
/// use caplan::{plan, Grid, PlanOptions};
/// let mut cells = vec![0u8; 12 * 8];
/// let grid = Grid::new(12, 8, &cells).unwrap();
/// let options = PlanOptions::default();
/// let mut planner = Planner::new(&grid, (10, 4), &options).unwrap();
/// planner.set_cells(&[(5, 3), (5, 4), (5, 5)], 2).unwrap();
/// for index in [3, 4, 5] {
///     cells[index * 12 + 5] = 2;
/// }
/// let now = Grid::new(12, 8, &cells).unwrap();
/// let kept = planner.plan((1, 4)).unwrap();
/// let whole = plan(&now, (1, 4), (10, 4), &options).unwrap();
/// assert_eq!(kept.route, whole.route);
/// assert_eq!(kept.field.values(), whole.field.values());
/// ```
#[derive(Clone)]
pub struct Planner {
    options: PlanOptions,
    costs: Costs,
    cell_size: f64,
    goal: Point,
    lattice: DynamicLattice,
    field: Field,
    last_update: Update,
}

impl std::fmt::Debug for Planner {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter
            .debug_struct("Planner")
            .field("shape", &self.shape())
            .field("goal", &self.goal)
            .field("options", &self.options)
            .finish_non_exhaustive()
    }
}

impl Planner {
    /// A planner on `grid` towards `goal` with `options`: every phase runs once on the
    /// whole map.
    ///
    /// # Errors
    /// [`Error::Parameter`] for a bad option, and those of [`Grid::check_endpoint`] for
    /// the goal.
    pub fn new(grid: &Grid<'_>, goal: Point, options: &PlanOptions) -> Result<Planner, Error> {
        let clock = Instant::now();
        let lattice = DynamicLattice::towards(grid, goal, options)?;
        let costs = options.costs()?;
        let mut planner = Planner {
            options: *options,
            costs,
            cell_size: grid.cell_size(),
            goal,
            lattice,
            field: Field::PerPlan,
            last_update: Update::default(),
        };
        planner.field = planner.new_field()?;
        // The kernels stop early when the call is cancelled: nothing partial is kept.
        crate::cancel::check()?;
        let whole = PhaseUpdate {
            method: Method::Whole,
            cells: grid.width() * grid.height(),
            seconds: 0.0,
        };
        planner.last_update = Update {
            enlarge: whole,
            shade: whole,
            diffuse: PhaseUpdate {
                method: planner.field_method(Method::Whole),
                ..whole
            },
            seconds: clock.elapsed().as_secs_f64(),
            ..Update::default()
        };
        Ok(planner)
    }

    /// The field for the current lattice, from scratch.
    fn new_field(&self) -> Result<Field, Error> {
        let diffusion = self.options.diffusion_options(None)?;
        let ticks = tick_ratio(self.costs.lateral(), self.costs.diagonal());
        let (width, height) = self.lattice.shape();
        Ok(match (self.options.diffusion, ticks) {
            (Diffusion::Exact, Some(ticks)) if TickField::fits(width * height, ticks) => {
                Field::Ticks(Box::new(TickField::diffuse(
                    self.lattice.lattice(),
                    &diffusion,
                    ticks,
                )?))
            }
            (Diffusion::Exact, _) => Field::Cached(None),
            _ => Field::PerPlan,
        })
    }

    /// How the field follows a change whose lattice part was `method`.
    fn field_method(&self, method: Method) -> Method {
        match self.field {
            Field::Ticks(_) => method,
            _ => Method::Deferred,
        }
    }

    /// Whether plans read a kept field (exact diffusion with a wave clock, or a field
    /// diffused since the last change) rather than diffusing one.
    pub fn keeps_field(&self) -> bool {
        matches!(self.field, Field::Ticks(_) | Field::Cached(Some(_)))
    }

    /// The options planned with.
    pub fn options(&self) -> &PlanOptions {
        &self.options
    }

    /// The goal.
    pub fn goal(&self) -> Point {
        self.goal
    }

    /// The current map, row-major.
    pub fn cells(&self) -> &[u8] {
        self.lattice.grid()
    }

    /// Columns and rows.
    pub fn shape(&self) -> (usize, usize) {
        self.lattice.shape()
    }

    /// The lattice after phases 1 and 2, with the goal and no start.
    pub fn lattice(&self) -> &Lattice {
        self.lattice.lattice()
    }

    /// The codes of the lattice (docs/model.md §1), row-major.
    pub fn codes(&self) -> &[u8] {
        self.lattice.codes()
    }

    /// What the last change and plan did.
    pub fn last_update(&self) -> &Update {
        &self.last_update
    }

    /// Bytes of the map, the lattice and the field the planner keeps.
    pub fn bytes(&self) -> usize {
        let field = match &self.field {
            Field::Ticks(ticks) => ticks.bytes(),
            Field::Cached(Some(field)) => field.values().len() * 8,
            _ => 0,
        };
        self.lattice.bytes() + field
    }

    /// The goal distance of the lattice without a start: the kept field (exact
    /// diffusion), else diffused now (literal diffusion then spreads over every
    /// reachable cell).
    ///
    /// # Errors
    /// None in practice (the lattice always has its goal).
    pub fn goal_distance(&mut self) -> Result<DistanceField, Error> {
        match &mut self.field {
            Field::Ticks(ticks) => Ok(ticks.field().clone()),
            Field::Cached(cached) => {
                let options = self.options.diffusion_options(None)?;
                let lattice = self.lattice.lattice();
                let field = cached.get_or_insert(diffuse_goal_distance(lattice, &options)?);
                Ok(field.clone())
            }
            Field::PerPlan => {
                let options = self.options.diffusion_options(None)?;
                diffuse_goal_distance(self.lattice.lattice(), &options)
            }
        }
    }

    /// Sets the map cells `cells` (`(x, y)`) to `value` (0 free, 1 wall, 2 obstacle)
    /// and repairs the lattice and the field.
    ///
    /// # Errors
    /// [`Error::Parameter`] for a cell outside the map, [`Error::BadCellValue`] for a
    /// value other than 0, 1 or 2, [`Error::Blocked`] when the goal would be blocked;
    /// the planner is unchanged then.
    pub fn set_cells(&mut self, cells: &[Point], value: u8) -> Result<&Update, Error> {
        let changes = checked_changes(cells, value, self.shape())?;
        self.change(&changes, Change::SetCells)
    }

    /// Replaces the map by `cells` (row-major, the same shape): only the cells that
    /// differ are applied.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] for another number of cells, [`Error::BadCellValue`],
    /// [`Error::Blocked`] when the goal would be blocked; the planner is unchanged then.
    pub fn update(&mut self, cells: &[u8]) -> Result<&Update, Error> {
        let changes = differences(self.lattice.grid(), self.shape(), cells)?;
        self.change(&changes, Change::Grid)
    }

    /// Moves the goal to `goal`: the lattice is repaired around both cells and the
    /// field diffused anew.
    ///
    /// # Errors
    /// Those of [`Grid::check_endpoint`] for the goal; the planner is unchanged then.
    pub fn set_goal(&mut self, goal: Point) -> Result<&Update, Error> {
        let clock = Instant::now();
        self.check_free(Endpoint::Goal, goal)?;
        let pins = Pins {
            start: None,
            goal: Some(goal),
        };
        let field_clock = Instant::now();
        let repair = shielded(|| {
            let repair = self.lattice.apply(&[], pins);
            self.goal = goal;
            self.field = self.new_field()?;
            Ok::<_, Error>(repair)
        })?;
        let mut update = self.lattice_update(
            &repair,
            Change::Goal,
            usize::from(repair != LatticeRepair::default()) * 2,
        );
        update.diffuse = PhaseUpdate {
            method: self.field_method(Method::Whole),
            cells: self.shape().0 * self.shape().1,
            seconds: field_clock.elapsed().as_secs_f64(),
        };
        update.seconds = clock.elapsed().as_secs_f64();
        self.last_update = update;
        Ok(&self.last_update)
    }

    /// `point` if it is a free cell of the map.
    fn check_free(&self, endpoint: Endpoint, point: Point) -> Result<Point, Error> {
        free_cell(self.lattice.grid(), self.shape(), endpoint, point)
    }

    /// Applies checked `changes` (row-major index, value).
    fn change(&mut self, changes: &[(usize, u8)], change: Change) -> Result<&Update, Error> {
        let clock = Instant::now();
        check_goal_stays_free(changes, self.goal, self.shape().0)?;
        let before = self.lattice.grid();
        let changed = changes
            .iter()
            .filter(|&&(index, value)| before[index] != value)
            .map(|&(index, _)| index)
            .collect::<std::collections::BTreeSet<_>>()
            .len();
        let pins = Pins::of(self.lattice.lattice());
        let update = shielded(|| {
            let repair = self.lattice.apply(changes, pins);
            let mut update = self.lattice_update(&repair, change, changed);
            self.repair_field(&repair, &mut update)?;
            Ok::<_, Error>(update)
        });
        let mut update = update?;
        update.seconds = clock.elapsed().as_secs_f64();
        self.last_update = update;
        Ok(&self.last_update)
    }

    /// Brings the field up to date with the lattice repair `repair`, recorded in
    /// `update`.
    ///
    /// # Errors
    /// Those of the full wave when it runs instead of the repair (none in practice: the
    /// lattice has its goal).
    fn repair_field(&mut self, repair: &LatticeRepair, update: &mut Update) -> Result<(), Error> {
        let clock = Instant::now();
        let flipped = !(repair.blocked.is_empty() && repair.opened.is_empty());
        match &mut self.field {
            Field::Ticks(ticks) if flipped => {
                let lattice = (self.lattice.lattice(), self.lattice.traversable());
                let done = ticks.repair(lattice, &repair.blocked, &repair.opened)?;
                update.raised = done.raised;
                update.lowered = done.lowered;
                update.diffuse = PhaseUpdate {
                    method: if done.whole {
                        Method::Whole
                    } else {
                        Method::Local
                    },
                    cells: done.raised + done.lowered,
                    seconds: clock.elapsed().as_secs_f64(),
                };
            }
            Field::Ticks(_) => {}
            Field::Cached(cached) => {
                if flipped {
                    *cached = None;
                    update.diffuse.method = Method::Deferred;
                }
            }
            Field::PerPlan => update.diffuse.method = Method::Deferred,
        }
        Ok(())
    }

    /// The record of a change whose lattice repair was `repair`.
    fn lattice_update(
        &self,
        repair: &LatticeRepair,
        change: Change,
        cells_changed: usize,
    ) -> Update {
        let method = |cells: usize| match (repair.whole, cells) {
            (true, _) => Method::Whole,
            (false, 0) => Method::Unchanged,
            (false, _) => Method::Local,
        };
        Update {
            change,
            cells_changed,
            enlarge: PhaseUpdate {
                method: method(repair.enlarge.0),
                cells: repair.enlarge.0,
                seconds: repair.enlarge.1,
            },
            shade: PhaseUpdate {
                method: if repair.whole {
                    Method::Whole
                } else {
                    method(repair.shade.0)
                },
                cells: repair.shade.0,
                seconds: repair.shade.1,
            },
            ..Update::default()
        }
    }
}
