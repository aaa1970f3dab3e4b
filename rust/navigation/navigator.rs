//! The robot's side of navigation: odometry, the route, the controller and the
//! replanning, with no knowledge of the world.
//!
//! A [`Navigator`] is what runs on the robot. Each control period its owner feeds it
//! the encoder readings ([`Navigator::encoders`]) and asks for the next action
//! ([`Navigator::next_action`]): wheel speeds for one period, a camera fix, or the end.
//! When a fix is asked for (every N moves, and at the route's end when replanning), the
//! owner locates the robot and hands the measured pose to [`Navigator::fix`], which
//! makes it the odometry's estimate and plans again from the robot's cell with the
//! variant.
//!
//! The simulation ([`super::simulate`]) owns one, and so does the Webots controller that
//! `caplan export-webots` writes: both drive with exactly this logic.

use super::controller::{Command, Driver, Phase, Step};
use super::robot::{arc_step, Pose};
use super::{centre, Options, PlanRecord};
use crate::dynamic::Planner;
use crate::error::Error;
use crate::grid::Grid;
use crate::lattice::Point;
use crate::metrics::Metrics;

/// Arrivals allowed within one control period before the navigator declares itself
/// stuck (a route whose every next cell is already reached cannot be driven).
const ARRIVALS_PER_PERIOD: usize = 64;

/// What the navigator wants for the next control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// Set these wheel speeds for one period.
    Wheels(Command),
    /// Locate the robot and call [`Navigator::fix`].
    Fix,
    /// Navigation is over.
    Done(Finish),
}

/// Why navigation ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Finish {
    /// The route was driven to its end, as the odometry believes (no camera check:
    /// replanning is off, or the camera placed the robot on a solid cell).
    RouteEnd,
    /// At the route's end the camera placed the robot in the goal cell.
    AtGoal,
    /// A plan found no route.
    NoRoute,
    /// Among moving obstacles, no route was left for the waiting time.
    Blocked,
    /// The controller arrived at target after target without moving.
    Stuck,
}

impl Finish {
    /// `route end`, `at goal`, `no route` or `stuck`.
    pub fn name(self) -> &'static str {
        match self {
            Finish::RouteEnd => "route end",
            Finish::AtGoal => "at goal",
            Finish::NoRoute => "no route",
            Finish::Blocked => "blocked",
            Finish::Stuck => "stuck",
        }
    }
}

/// Odometry from absolute encoder readings (radians), with the nominal constants.
#[derive(Clone, Debug)]
struct Odometry {
    previous: Option<[f64; 2]>,
    estimate: Pose,
}

/// The robot's navigation state.
#[derive(Clone, Debug)]
pub struct Navigator {
    width: usize,
    height: usize,
    cells: Vec<u8>,
    cell_size: f64,
    goal: Point,
    options: Options,
    odometry: Odometry,
    driver: Driver,
    targets: Vec<(f64, f64)>,
    next_target: usize,
    polyline: Vec<(f64, f64)>,
    route: Vec<Point>,
    moves: usize,
    moves_since_plan: usize,
    replanning: bool,
    awaiting_fix: bool,
    fix_at_end: bool,
    approached: bool,
    done: Option<Finish>,
    plans: Vec<PlanRecord>,
    /// Plans made, the first included (the records stop at [`MAX_PLAN_RECORDS`]).
    plan_count: usize,
    planned: Option<Metrics>,
    /// The planner every plan reads, kept as the camera's map changes (none for a
    /// given route).
    planner: Option<Planner>,
    /// While no route is left among moving obstacles: periods until the camera looks
    /// again, and periods waited.
    waiting: Option<(u64, u64)>,
}

/// The most plans a navigator keeps the record of (each holds a route).
pub const MAX_PLAN_RECORDS: usize = 4096;

impl Navigator {
    /// Plans the route from `start` to `goal` on `grid` (whose cell size is the
    /// world's), or takes `options.route`, and stands at the start cell's centre facing
    /// `options.heading` (default: the route's first move). Of `options` it uses the
    /// planner's options, the robot, the controller, the route and the heading.
    ///
    /// # Errors
    /// Those of [`crate::planner::plan`], and [`Error::Parameter`] for a given route
    /// that does not run from the start to the goal inside the map, or a bad robot,
    /// controller or heading. No route is not an error: the navigator is then done
    /// ([`Finish::NoRoute`]).
    pub fn new(
        grid: &Grid<'_>,
        start: Point,
        goal: Point,
        options: &Options,
    ) -> Result<Navigator, Error> {
        grid.lattice(Some(start), Some(goal))?;
        options.plan.costs()?;
        options.robot.validate()?;
        options.controller.validate(&options.robot)?;
        let (width, height, size) = (grid.width(), grid.height(), grid.cell_size());
        if let Some(heading) = options.heading {
            if !heading.is_finite() {
                return Err(Error::Parameter(format!(
                    "the heading must be finite, not {heading}"
                )));
            }
        }
        if let Some(route) = &options.route {
            if route.first() != Some(&start) || route.last() != Some(&goal) {
                return Err(Error::Parameter(format!(
                    "a given route must begin at the start {start:?} and end at the goal {goal:?}"
                )));
            }
            if let Some(cell) = route.iter().find(|c| c.0 >= width || c.1 >= height) {
                return Err(Error::Parameter(format!(
                    "the route's cell {cell:?} is outside the {width} x {height} map"
                )));
            }
        }
        let (x, y) = centre(start, size);
        let mut navigator = Navigator {
            width,
            height,
            cells: grid.cells().to_vec(),
            cell_size: size,
            goal,
            options: options.clone(),
            odometry: Odometry {
                previous: None,
                estimate: Pose { x, y, theta: 0.0 },
            },
            driver: Driver::new(options.controller, options.robot),
            targets: Vec::new(),
            next_target: 0,
            polyline: vec![(x, y)],
            route: vec![start],
            moves: 0,
            moves_since_plan: 0,
            replanning: options.route.is_none() && options.controller.replan_every > 0,
            awaiting_fix: false,
            fix_at_end: false,
            approached: false,
            done: None,
            plans: Vec::new(),
            plan_count: 0,
            planned: None,
            planner: None,
            waiting: None,
        };
        match &options.route {
            Some(route) => {
                navigator.follow(route.clone());
                navigator.plan_count = 1;
                navigator.plans.push(PlanRecord {
                    time: 0.0,
                    moves: 0,
                    cell: start,
                    route: route.clone(),
                    shading_dropped: false,
                });
            }
            None => {
                navigator.planner = Some(Planner::new(grid, goal, &options.plan)?);
                if !navigator.replan(start, 0.0)? {
                    navigator.done = Some(Finish::NoRoute);
                }
            }
        }
        let first = navigator.polyline.get(1).copied();
        navigator.odometry.estimate.theta = options.heading.unwrap_or(match first {
            Some((next_x, next_y)) => (next_y - y).atan2(next_x - x),
            None => 0.0,
        });
        Ok(navigator)
    }

    /// The odometry's estimated pose.
    pub fn estimate(&self) -> Pose {
        self.odometry.estimate
    }

    /// Replaces the estimated pose without replanning (an initial fix).
    pub fn locate(&mut self, pose: Pose) {
        self.odometry.estimate = pose;
    }

    /// The encoders' absolute readings (left, right), radians: the odometry integrates
    /// the change since the previous readings (the first call only sets them).
    pub fn encoders(&mut self, readings: [f64; 2]) {
        if let Some(previous) = self.odometry.previous {
            let radius = self.options.robot.wheel_radius;
            self.odometry.estimate = arc_step(
                self.odometry.estimate,
                (readings[0] - previous[0]) * radius,
                (readings[1] - previous[1]) * radius,
                self.options.robot.axle,
            );
        }
        self.odometry.previous = Some(readings);
    }

    /// The action for the next control period.
    pub fn next_action(&mut self) -> Action {
        if let Some(finish) = self.done {
            return Action::Done(finish);
        }
        if self.awaiting_fix {
            return Action::Fix;
        }
        if let Some((left, waited)) = self.waiting {
            if left == 0 {
                // Looks again after another interval unless this fix ends the wait (a
                // fix off the free floor keeps it).
                let interval = self.periods(self.options.waiting.interval);
                self.waiting = Some((interval, waited));
                self.awaiting_fix = true;
                return Action::Fix;
            }
            self.waiting = Some((left - 1, waited + 1));
            return Action::Wheels(Command {
                left: 0.0,
                right: 0.0,
                phase: Phase::Idle,
            });
        }
        for _ in 0..ARRIVALS_PER_PERIOD {
            let target = self.targets[self.next_target];
            if let Step::Wheels(command) = self.driver.step(&self.odometry.estimate, target) {
                return Action::Wheels(command);
            }
            self.moves += 1;
            self.moves_since_plan += 1;
            self.next_target += 1;
            self.driver.start_move();
            let finished = self.next_target == self.targets.len();
            if finished && !self.replanning {
                self.done = Some(Finish::RouteEnd);
                return Action::Done(Finish::RouteEnd);
            }
            let due = self.moves_since_plan >= self.options.controller.replan_every;
            if finished || (self.replanning && due) {
                self.awaiting_fix = true;
                self.fix_at_end = finished;
                return Action::Fix;
            }
        }
        self.done = Some(Finish::Stuck);
        Action::Done(Finish::Stuck)
    }

    /// The camera's measured pose at `time` seconds: it becomes the estimate, and the
    /// route is planned again from its cell. At the route's end, navigation is over if
    /// that cell is the goal; if the robot stands more than the controller's lateral
    /// tolerance off the goal's centre, it first drives there (once) and is located
    /// again.
    ///
    /// # Errors
    /// Those of [`crate::planner::plan`] (none for a map that planned once).
    pub fn fix(&mut self, measured: Pose, time: f64) -> Result<(), Error> {
        self.odometry.estimate = measured;
        self.awaiting_fix = false;
        let at_end = std::mem::take(&mut self.fix_at_end);
        let Some(cell) = self.free_cell(measured) else {
            // On a solid cell or off the map: keep the route if one is left.
            if at_end || self.next_target >= self.targets.len() {
                self.done = Some(Finish::RouteEnd);
            }
            return Ok(());
        };
        if at_end && cell == self.goal {
            let (x, y) = centre(self.goal, self.cell_size);
            let off = (measured.x - x).hypot(measured.y - y);
            if off > self.options.controller.lateral_tolerance && !self.approached {
                // In the goal cell but off its centre: one more move, to the centre.
                self.approached = true;
                self.follow(vec![self.goal]);
            } else {
                self.done = Some(Finish::AtGoal);
            }
            return Ok(());
        }
        if self.replan(cell, time)? {
            self.waiting = None;
        } else if self.options.moving() {
            self.wait();
        } else {
            self.done = Some(Finish::NoRoute);
        }
        Ok(())
    }

    /// Stands still until the camera looks again, or ends blocked once the waiting
    /// time is over.
    fn wait(&mut self) {
        let waited = self.waiting.map_or(0, |(_, waited)| waited);
        if waited >= self.periods(self.options.waiting.timeout) {
            self.done = Some(Finish::Blocked);
            return;
        }
        self.waiting = Some((self.periods(self.options.waiting.interval), waited));
    }

    /// Control periods in `seconds`, at least one.
    fn periods(&self, seconds: f64) -> u64 {
        let period = self.options.controller.control_period;
        (seconds / period).ceil().max(1.0) as u64
    }

    /// The camera's view of the map, moving obstacles included: the planner is
    /// repaired where it differs from the last one. Returns whether any cell changed.
    ///
    /// # Errors
    /// Those of [`Planner::update`]: a map of another shape or values, or the goal
    /// blocked (the camera keeps the goal's cell free).
    pub fn observe(&mut self, cells: &[u8]) -> Result<bool, Error> {
        match &mut self.planner {
            Some(planner) => Ok(planner.update(cells)?.cells_changed > 0),
            None => Ok(false),
        }
    }

    /// The planner every plan reads (none for a given route).
    pub fn planner(&self) -> Option<&Planner> {
        self.planner.as_ref()
    }

    /// Whether the robot stands waiting for a route.
    pub fn waiting(&self) -> bool {
        self.waiting.is_some()
    }

    /// The cell of a measured pose if it lies in the map on a free cell.
    fn free_cell(&self, pose: Pose) -> Option<Point> {
        let size = self.cell_size;
        let (x, y) = ((pose.x / size).floor(), (pose.y / size).floor());
        if !(x >= 0.0 && y >= 0.0 && x < self.width as f64 && y < self.height as f64) {
            return None;
        }
        let cell = (x as usize, y as usize);
        matches!(self.cells[cell.1 * self.width + cell.0], 0).then_some(cell)
    }

    /// Plans from `cell` and follows the route; `false` without a route. The planner
    /// keeps its field between plans, so a replan on an unchanged map reads the route
    /// off it (docs/model.md §9).
    fn replan(&mut self, cell: Point, time: f64) -> Result<bool, Error> {
        let Some(planner) = &mut self.planner else {
            return Ok(false);
        };
        let found = planner.route(cell)?;
        let Some(route) = found.route else {
            return Ok(false);
        };
        if self.plans.is_empty() {
            self.planned = found.metrics;
        }
        self.plan_count += 1;
        if self.plans.len() == MAX_PLAN_RECORDS {
            self.follow(route.cells);
            return Ok(true);
        }
        self.plans.push(PlanRecord {
            time,
            moves: self.moves,
            cell,
            route: route.cells.clone(),
            shading_dropped: found.shading_dropped,
        });
        self.follow(route.cells);
        Ok(true)
    }

    /// Makes `route` the active route: its cells after the first are the targets (the
    /// one cell itself for a one-cell route).
    fn follow(&mut self, route: Vec<Point>) {
        let size = self.cell_size;
        self.polyline = route.iter().map(|&cell| centre(cell, size)).collect();
        self.targets = if route.len() > 1 {
            self.polyline[1..].to_vec()
        } else {
            self.polyline.clone()
        };
        self.route = route;
        self.next_target = 0;
        self.moves_since_plan = 0;
        self.driver.start_move();
    }

    /// Centres of the active route's cells, metres.
    pub fn polyline(&self) -> &[(f64, f64)] {
        &self.polyline
    }

    /// The active route's cells.
    pub fn route(&self) -> &[Point] {
        &self.route
    }

    /// The target of the current move, metres (`None` once done).
    pub fn target(&self) -> Option<(f64, f64)> {
        if self.done.is_some() {
            return None;
        }
        self.targets.get(self.next_target).copied()
    }

    /// Moves completed.
    pub fn moves(&self) -> usize {
        self.moves
    }

    /// Rotations in place begun.
    pub fn rotations(&self) -> usize {
        self.driver.rotations
    }

    /// Plans made so far, the first one included.
    pub fn plan_count(&self) -> usize {
        self.plan_count
    }

    /// Every plan so far, the first one first (at most [`MAX_PLAN_RECORDS`]).
    pub fn plans(&self) -> &[PlanRecord] {
        &self.plans
    }

    /// Metrics of the first plan (`None` for a given route or no route).
    pub fn planned(&self) -> Option<Metrics> {
        self.planned
    }

    /// Why navigation ended, once it has.
    pub fn finish(&self) -> Option<Finish> {
        self.done
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::navigation::Noise;

    /// Drives `navigator` for at most `steps` actions, its estimate put onto each
    /// target as it is asked for (every call an arrival) and every fix made at the
    /// estimate, then handed to `after_fix`; a drive that ends must end at the goal.
    /// Returns the fixes made.
    pub(in crate::navigation) fn drive_teleported(
        navigator: &mut Navigator,
        steps: usize,
        mut after_fix: impl FnMut(&Navigator),
    ) -> usize {
        let mut fixes = 0;
        for _ in 0..steps {
            match navigator.next_action() {
                Action::Wheels(_) => {
                    let (x, y) = navigator.target().unwrap();
                    navigator.locate(Pose { x, y, theta: 0.0 });
                }
                Action::Fix => {
                    fixes += 1;
                    navigator.fix(navigator.estimate(), 0.0).unwrap();
                    after_fix(navigator);
                }
                Action::Done(finish) => {
                    assert_eq!(finish, Finish::AtGoal);
                    break;
                }
            }
        }
        fixes
    }

    #[test]
    fn the_navigator_asks_for_a_fix_every_n_moves() {
        let width = 10;
        let cells = vec![0u8; width * 3];
        let options = Options {
            noise: Noise::NONE,
            ..Options::default()
        };
        let size = 0.07;
        let grid = Grid::new(width, 3, &cells)
            .unwrap()
            .with_cell_size(size)
            .unwrap();
        let mut navigator = Navigator::new(&grid, (0, 1), (9, 1), &options).unwrap();
        navigator.encoders([0.0, 0.0]);
        let fixes = drive_teleported(&mut navigator, 40, |_| {});
        // 9 moves: fixes after moves 5 and 9 (the end).
        assert_eq!(fixes, 2);
        assert_eq!(navigator.moves(), 9);
        assert_eq!(navigator.plans().len(), 2);
        assert_eq!(navigator.plans()[1].cell, (5, 1));
        assert!((navigator.estimate().x - 9.5 * size).abs() < 1e-12);
    }
}
