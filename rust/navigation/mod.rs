//! Navigation with replanning (SPEC §9): a simulated differential-drive robot drives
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
//! // A 12 x 8 room with a wall border.
//! let (width, height) = (12, 8);
//! let cells: Vec<u8> = (0..width * height)
//!     .map(|i| {
//!         let (x, y) = (i % width, i / width);
//!         u8::from(x == 0 || y == 0 || x == width - 1 || y == height - 1)
//!     })
//!     .collect();
//! let options = Options { noise: Noise::NONE, ..Options::default() };
//! let run = simulate(width, height, &cells, (2, 2), (9, 5), &options).unwrap();
//! assert_eq!(run.outcome, Outcome::Reached);
//! assert!(run.summary.final_error < 0.001);
//! ```

pub mod controller;
pub mod navigator;
pub mod noise;
pub mod robot;
pub mod world;

pub use controller::{Command, Controller, Driver, Phase, Step};
pub use navigator::{Action, Finish, Navigator};
pub use noise::{Noise, Rng, Slip, Streams};
pub use robot::{arc_step, wrap_angle, Pose, Robot};
pub use world::{solid_boxes, ContactMode, Overlap, World};

use crate::error::Error;
use crate::lattice::Point;
use crate::metrics::Metrics;
use crate::planner::{PlanOptions, Variant};
use rayon::prelude::*;

/// Everything a run needs besides the map and its endpoints.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The variant every plan and replan uses.
    pub variant: Variant,
    /// The planner's options; `cell_size` is the world's cell size in metres too.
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
}

impl Default for Options {
    /// PATHP+D+S on 7 cm cells (the paper's E3), the e-puck, the `medium` error model,
    /// the paper's controller replanning every 5 moves, sliding contacts, seed 0, at
    /// most 30 simulated minutes.
    fn default() -> Self {
        Options {
            variant: Variant::PathpDS,
            plan: PlanOptions {
                cell_size: 0.07,
                ..PlanOptions::default()
            },
            robot: Robot::EPUCK,
            noise: Noise::MEDIUM,
            controller: Controller::default(),
            contact: ContactMode::Slide,
            seed: 0,
            max_time: 1800.0,
            route: None,
            heading: None,
            slips: Vec::new(),
        }
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The route was driven to its end and the robot stands in the goal cell.
    Reached,
    /// The route was driven to its end (as the robot believes) but the robot stands
    /// elsewhere.
    Missed,
    /// A plan or replan found no route.
    NoRoute,
    /// The simulated time ran out.
    Timeout,
}

impl Outcome {
    /// `reached`, `missed`, `no route` or `timeout`.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Missed => "missed",
            Outcome::NoRoute => "no route",
            Outcome::Timeout => "timeout",
        }
    }
}

/// The robot's state at the start of one control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Simulated seconds.
    pub time: f64,
    /// The true pose.
    pub pose: Pose,
    /// The odometry's estimate.
    pub estimate: Pose,
    /// Commanded wheel speeds (left, right), rad/s, held until the next sample.
    pub wheels: [f64; 2],
    /// What the robot does until the next sample.
    pub phase: Phase,
    /// Whether the disc touched a wall or obstacle before the next sample.
    pub touching: bool,
}

/// One plan of a run (the first, or a replan).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanRecord {
    /// Simulated seconds.
    pub time: f64,
    /// Moves completed before it.
    pub moves: usize,
    /// The cell planned from.
    pub cell: Point,
    /// The route, from that cell to the goal.
    pub route: Vec<Point>,
    /// The variant's shading was dropped for this plan (SPEC §3).
    pub shading_dropped: bool,
}

/// One camera fix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fix {
    /// Simulated seconds.
    pub time: f64,
    /// The true pose.
    pub pose: Pose,
    /// The camera's measurement, which replaces the odometry's estimate.
    pub measured: Pose,
    /// The cell of the measured position.
    pub cell: (i64, i64),
}

/// The start of a contact with a wall or obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Simulated seconds.
    pub time: f64,
    /// The robot's centre, metres.
    pub position: (f64, f64),
    /// The solid cell touched (outside the map when a coordinate is out of range).
    pub cell: (i64, i64),
}

/// The robot's true constants in a run, drawn by the error model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrueWheels {
    /// Left wheel radius, metres.
    pub left_radius: f64,
    /// Right wheel radius, metres.
    pub right_radius: f64,
    /// Axle, metres.
    pub axle: f64,
}

/// The measures of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Summary {
    /// Seconds from the start to the end of the run.
    pub travel_time: f64,
    /// Seconds spent rotating in place.
    pub turning_time: f64,
    /// Seconds spent driving.
    pub driving_time: f64,
    /// Rotations in place executed.
    pub rotations: usize,
    /// Degrees turned while rotating in place (true heading).
    pub turning_deg: f64,
    /// Length of the path the robot's centre drove, metres.
    pub distance: f64,
    /// Moves completed (a move ends at a cell's centre, as the robot believes).
    pub moves: usize,
    /// Plans, the first one included.
    pub plans: usize,
    /// Mean distance of the robot's centre from the active route's polyline, metres
    /// (over the control periods).
    pub deviation_mean: f64,
    /// Largest such distance, metres.
    pub deviation_max: f64,
    /// Distance of the final position from the goal cell's centre, metres.
    pub final_error: f64,
    /// Distance between the odometry's estimate and the true position at the end,
    /// metres.
    pub drift_final: f64,
    /// Largest such distance during the run, metres.
    pub drift_max: f64,
    /// Heading error of the odometry at the end, degrees.
    pub heading_drift_final: f64,
    /// Largest heading error of the odometry, degrees.
    pub heading_drift_max: f64,
    /// Contacts with walls or obstacles (each begins when the disc starts touching).
    pub contacts: usize,
    /// Time of the first contact, seconds.
    pub first_contact: Option<f64>,
    /// Seconds spent touching.
    pub contact_time: f64,
    /// Length of the first route's polyline, metres.
    pub planned_length: f64,
}

/// The record of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// How it ended.
    pub outcome: Outcome,
    /// The seed.
    pub seed: u64,
    /// One sample per control period, and one at the end.
    pub samples: Vec<Sample>,
    /// Every plan, the first one first.
    pub plans: Vec<PlanRecord>,
    /// Metrics of the first plan (`None` for a given route or no route).
    pub planned: Option<Metrics>,
    /// Every camera fix.
    pub fixes: Vec<Fix>,
    /// Every contact.
    pub contacts: Vec<Contact>,
    /// The true wheel radii and axle of this run.
    pub wheels: TrueWheels,
    /// The measures.
    pub summary: Summary,
}

/// Longest stretch a wheel rolls in one physics sub-step, metres: collisions are
/// checked at least this finely.
const SUBSTEP: f64 = 0.0005;

/// Drives the robot from `start` to `goal` on a map of `width` × `height` row-major
/// cells (0 free, 1 wall, 2 obstacle) and records the run.
///
/// # Errors
/// Those of [`Navigator::new`] for the map, endpoints, robot, controller and route,
/// and [`Error::InvalidParameter`] for a bad noise model, time limit or slip. A plan
/// that finds no route is not an error: the run ends with [`Outcome::NoRoute`].
pub fn simulate(
    width: usize,
    height: usize,
    cells: &[u8],
    start: Point,
    goal: Point,
    options: &Options,
) -> Result<Run, Error> {
    validate(options)?;
    let navigator = Navigator::new(width, height, cells, start, goal, options)?;
    let mut simulation = Simulation::new(width, height, cells, goal, options, navigator);
    let outcome = simulation.run()?;
    Ok(simulation.finish(outcome))
}

/// [`simulate`] once per seed, in parallel; runs in the order of `seeds`.
///
/// # Errors
/// Those of [`simulate`].
pub fn simulate_many(
    width: usize,
    height: usize,
    cells: &[u8],
    start: Point,
    goal: Point,
    options: &Options,
    seeds: &[u64],
) -> Result<Vec<Run>, Error> {
    validate(options)?;
    // Checks the map, endpoints and the rest once, before any run.
    Navigator::new(width, height, cells, start, goal, options)?;
    seeds
        .par_iter()
        .map(|&seed| {
            let options = Options {
                seed,
                ..options.clone()
            };
            simulate(width, height, cells, start, goal, &options)
        })
        .collect()
}

/// Checks what the navigator does not: the error model, the time limit, the slips.
fn validate(options: &Options) -> Result<(), Error> {
    options.noise.validate()?;
    if !(options.max_time.is_finite() && options.max_time > 0.0) {
        return Err(Error::InvalidParameter(format!(
            "the time limit must be a positive finite number of seconds, not {}",
            options.max_time
        )));
    }
    for slip in &options.slips {
        if ![slip.time, slip.dx, slip.dy, slip.dtheta]
            .iter()
            .all(|value| value.is_finite())
        {
            return Err(Error::InvalidParameter(format!(
                "an injected slip must hold finite numbers, not {slip:?}"
            )));
        }
    }
    Ok(())
}

/// The world's side of a run in progress: the true pose, the wheels, the walls, the
/// camera, and the record.
struct Simulation<'a> {
    goal: Point,
    options: &'a Options,
    world: World,
    streams: Streams,
    wheels: TrueWheels,
    pose: Pose,
    /// The wheels' shaft angles, radians.
    shafts: [f64; 2],
    navigator: Navigator,
    touching: bool,
    time: f64,
    samples: Vec<Sample>,
    fixes: Vec<Fix>,
    contacts: Vec<Contact>,
    summary: Summary,
    deviation_sum: f64,
    next_slip: usize,
    slips: Vec<Slip>,
}

impl<'a> Simulation<'a> {
    fn new(
        width: usize,
        height: usize,
        cells: &[u8],
        goal: Point,
        options: &'a Options,
        navigator: Navigator,
    ) -> Simulation<'a> {
        let robot = options.robot;
        let mut streams = Streams::new(options.seed);
        let noise = options.noise;
        // Systematic errors: one draw per run, kept within ±50 % of nominal.
        let mut draw = |nominal: f64, sigma: f64| {
            nominal * (1.0 + sigma * streams.robot.normal()).clamp(0.5, 1.5)
        };
        let wheels = TrueWheels {
            left_radius: draw(robot.wheel_radius, noise.wheel_radius),
            right_radius: draw(robot.wheel_radius, noise.wheel_radius),
            axle: draw(robot.axle, noise.axle),
        };
        let mut slips = options.slips.clone();
        slips.sort_by(|a, b| a.time.total_cmp(&b.time));
        Simulation {
            goal,
            options,
            world: World::new(width, height, cells, options.plan.cell_size, robot.radius()),
            streams,
            wheels,
            pose: navigator.estimate(),
            shafts: [0.0; 2],
            navigator,
            touching: false,
            time: 0.0,
            samples: Vec::new(),
            fixes: Vec::new(),
            contacts: Vec::new(),
            summary: Summary::default(),
            deviation_sum: 0.0,
            next_slip: 0,
            slips,
        }
    }

    fn run(&mut self) -> Result<Outcome, Error> {
        self.summary.planned_length = polyline_length(self.navigator.polyline());
        // The disc may not fit its start cell (a 71 mm e-puck in 70 mm cells by a wall).
        self.push_out_of_walls();
        self.navigator.encoders(self.readings());
        let period = self.options.controller.control_period;
        let mut period_index: u64 = 0;
        loop {
            self.time = period_index as f64 * period;
            if self.time > self.options.max_time {
                return Ok(Outcome::Timeout);
            }
            self.inject_slips();
            let command = loop {
                match self.navigator.next_action() {
                    Action::Wheels(command) => break command,
                    Action::Fix => {
                        let measured = self.camera();
                        self.navigator.fix(measured, self.time)?;
                    }
                    Action::Done(finish) => return Ok(self.outcome(finish)),
                }
            };
            self.sample(command);
            self.advance(command);
            self.navigator.encoders(self.readings());
            period_index += 1;
        }
    }

    fn outcome(&self, finish: Finish) -> Outcome {
        match finish {
            Finish::NoRoute => Outcome::NoRoute,
            Finish::Stuck => Outcome::Timeout,
            Finish::RouteEnd | Finish::AtGoal => {
                let cell = self.world.cell_of(self.pose.x, self.pose.y);
                if cell == (self.goal.0 as i64, self.goal.1 as i64) {
                    Outcome::Reached
                } else {
                    Outcome::Missed
                }
            }
        }
    }

    /// The encoders' readings: each shaft angle rounded to a whole encoder step.
    fn readings(&self) -> [f64; 2] {
        let resolution = self.options.robot.encoder_resolution();
        self.shafts
            .map(|angle| (angle / resolution).round() * resolution)
    }

    /// The overhead camera's measurement of the true pose.
    fn camera(&mut self) -> Pose {
        let noise = self.options.noise;
        let camera = &mut self.streams.camera;
        let measured = Pose {
            x: self.pose.x + noise.camera_position * camera.normal(),
            y: self.pose.y + noise.camera_position * camera.normal(),
            theta: self.pose.theta + noise.camera_heading * camera.normal(),
        };
        self.fixes.push(Fix {
            time: self.time,
            pose: self.pose,
            measured,
            cell: self.world.cell_of(measured.x, measured.y),
        });
        measured
    }

    fn push_out_of_walls(&mut self) {
        if let Some(overlap) = self.world.overlap(self.pose.x, self.pose.y) {
            let (x, y) = self.world.push_out((self.pose.x, self.pose.y));
            self.pose.x = x;
            self.pose.y = y;
            if !self.touching {
                self.record_contact(self.time, overlap.cell);
            }
        }
    }

    fn inject_slips(&mut self) {
        while self.next_slip < self.slips.len() && self.slips[self.next_slip].time <= self.time {
            let slip = self.slips[self.next_slip];
            self.pose.x += slip.dx;
            self.pose.y += slip.dy;
            self.pose.theta += slip.dtheta;
            self.push_out_of_walls();
            self.next_slip += 1;
        }
    }

    fn record_contact(&mut self, time: f64, cell: (i64, i64)) {
        self.summary.contacts += 1;
        self.summary.first_contact.get_or_insert(time);
        self.contacts.push(Contact {
            time,
            position: (self.pose.x, self.pose.y),
            cell,
        });
    }

    /// Records the state at the start of a period with the command that follows.
    fn sample(&mut self, command: Command) {
        let estimate = self.navigator.estimate();
        let deviation = distance_to_polyline((self.pose.x, self.pose.y), self.navigator.polyline());
        self.deviation_sum += deviation;
        self.summary.deviation_max = self.summary.deviation_max.max(deviation);
        let drift = estimate.distance(&self.pose);
        let heading_drift = wrap_angle(estimate.theta - self.pose.theta)
            .abs()
            .to_degrees();
        self.summary.drift_max = self.summary.drift_max.max(drift);
        self.summary.heading_drift_max = self.summary.heading_drift_max.max(heading_drift);
        self.samples.push(Sample {
            time: self.time,
            pose: self.pose,
            estimate,
            wheels: [command.left, command.right],
            phase: command.phase,
            touching: false,
        });
    }

    /// One control period of physics: the wheels turn at the commanded speeds, their
    /// contact points slip, the disc meets the walls, the shafts turn.
    fn advance(&mut self, command: Command) {
        let period = self.options.controller.control_period;
        let (left, right) = (command.left * period, command.right * period);
        let wheels = self.wheels;
        let rolled = (left.abs() * wheels.left_radius).max(right.abs() * wheels.right_radius);
        let substeps = ((rolled / SUBSTEP).ceil() as usize).max(1);
        let slip = self.options.noise.slip;
        let mut touched_now = false;
        let heading_before = self.pose.theta;
        for index in 0..substeps {
            let mut left_ground = left / substeps as f64 * wheels.left_radius;
            let mut right_ground = right / substeps as f64 * wheels.right_radius;
            if slip > 0.0 {
                left_ground += slip * left_ground.abs().sqrt() * self.streams.slip.normal();
                right_ground += slip * right_ground.abs().sqrt() * self.streams.slip.normal();
            }
            let moved = arc_step(self.pose, left_ground, right_ground, wheels.axle);
            let from = (self.pose.x, self.pose.y);
            let (position, touched) =
                self.world
                    .resolve(from, (moved.x, moved.y), self.options.contact);
            self.summary.distance += (position.0 - from.0).hypot(position.1 - from.1);
            self.pose = Pose {
                x: position.0,
                y: position.1,
                theta: moved.theta,
            };
            match touched {
                Some(cell) => {
                    if !self.touching {
                        let time = self.time + (index + 1) as f64 / substeps as f64 * period;
                        self.record_contact(time, cell);
                    }
                    self.touching = true;
                    touched_now = true;
                    self.summary.contact_time += period / substeps as f64;
                }
                None => self.touching = false,
            }
        }
        self.shafts[0] += left;
        self.shafts[1] += right;
        if let Some(sample) = self.samples.last_mut() {
            sample.touching = touched_now;
        }
        match command.phase {
            Phase::Turn => {
                self.summary.turning_time += period;
                self.summary.turning_deg += (self.pose.theta - heading_before).abs().to_degrees();
            }
            Phase::Drive => self.summary.driving_time += period,
            Phase::Idle => {}
        }
    }

    fn finish(mut self, outcome: Outcome) -> Run {
        self.sample(Command {
            left: 0.0,
            right: 0.0,
            phase: Phase::Idle,
        });
        let estimate = self.navigator.estimate();
        let summary = &mut self.summary;
        summary.travel_time = self.time;
        summary.rotations = self.navigator.rotations();
        summary.moves = self.navigator.moves();
        summary.plans = self.navigator.plans().len();
        summary.deviation_mean = self.deviation_sum / self.samples.len() as f64;
        let (goal_x, goal_y) = centre(self.goal, self.options.plan.cell_size);
        summary.final_error = (self.pose.x - goal_x).hypot(self.pose.y - goal_y);
        summary.drift_final = estimate.distance(&self.pose);
        summary.heading_drift_final = wrap_angle(estimate.theta - self.pose.theta)
            .abs()
            .to_degrees();
        Run {
            outcome,
            seed: self.options.seed,
            samples: self.samples,
            plans: self.navigator.plans().to_vec(),
            planned: self.navigator.planned(),
            fixes: self.fixes,
            contacts: self.contacts,
            wheels: self.wheels,
            summary: self.summary,
        }
    }
}

/// The centre of cell `(x, y)`, metres.
pub(crate) fn centre(cell: Point, size: f64) -> (f64, f64) {
    ((cell.0 as f64 + 0.5) * size, (cell.1 as f64 + 0.5) * size)
}

fn polyline_length(points: &[(f64, f64)]) -> f64 {
    points
        .windows(2)
        .map(|pair| (pair[1].0 - pair[0].0).hypot(pair[1].1 - pair[0].1))
        .sum()
}

/// Distance from `point` to the nearest segment of the polyline (to its one point when
/// it has one).
fn distance_to_polyline(point: (f64, f64), points: &[(f64, f64)]) -> f64 {
    if points.len() == 1 {
        return (point.0 - points[0].0).hypot(point.1 - points[0].1);
    }
    points
        .windows(2)
        .map(|pair| {
            let (a, b) = (pair[0], pair[1]);
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let length = dx * dx + dy * dy;
            let along = if length > 0.0 {
                (((point.0 - a.0) * dx + (point.1 - a.1) * dy) / length).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (point.0 - a.0 - along * dx).hypot(point.1 - a.1 - along * dy)
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::lattice::map_from_text as map;

    /// A 16 x 11 room with a wall border and a block of obstacles in the middle.
    fn room() -> (usize, usize, Vec<u8>) {
        map("WWWWWWWWWWWWWWWW\n\
             W..............W\n\
             W..............W\n\
             W..............W\n\
             W......##......W\n\
             W......##......W\n\
             W......##......W\n\
             W..............W\n\
             W..............W\n\
             W..............W\n\
             WWWWWWWWWWWWWWWW")
    }

    fn ideal() -> Options {
        Options {
            noise: Noise::NONE,
            ..Options::default()
        }
    }

    #[test]
    fn an_ideal_robot_reaches_the_goal_centre_without_contact() {
        let (width, height, cells) = room();
        let run = simulate(width, height, &cells, (2, 5), (13, 5), &ideal()).unwrap();
        assert_eq!(run.outcome, Outcome::Reached);
        assert!(run.summary.final_error < 0.001, "{:?}", run.summary);
        assert_eq!(run.summary.contacts, 0);
        assert!(run.summary.plans > 1, "replanned every 5 moves");
        let moves = run.plans[0].route.len() - 1;
        assert_eq!(run.summary.moves, moves, "{:?}", run.plans);
        assert!(run.summary.deviation_max < 0.002, "{:?}", run.summary);
        let total = run.summary.turning_time + run.summary.driving_time;
        assert!((total - run.summary.travel_time).abs() < 1e-9);
    }

    #[test]
    fn the_same_seed_gives_the_same_run() {
        let (width, height, cells) = room();
        let options = Options {
            seed: 11,
            ..Options::default()
        };
        let a = simulate(width, height, &cells, (2, 2), (13, 8), &options).unwrap();
        let b = simulate(width, height, &cells, (2, 2), (13, 8), &options).unwrap();
        assert_eq!(a, b);
        let other = Options {
            seed: 12,
            ..options
        };
        let c = simulate(width, height, &cells, (2, 2), (13, 8), &other).unwrap();
        assert_ne!(a.summary, c.summary);
    }

    #[test]
    fn a_route_through_a_wall_makes_contact() {
        let (width, height, cells) = room();
        let route: Vec<Point> = (2..=13).map(|x| (x, 5)).collect();
        for contact in [ContactMode::Slide, ContactMode::Stop] {
            let options = Options {
                route: Some(route.clone()),
                contact,
                ..ideal()
            };
            let run = simulate(width, height, &cells, (2, 5), (13, 5), &options).unwrap();
            assert!(run.summary.contacts > 0, "{contact:?}");
            let first = run.summary.first_contact.unwrap();
            // The disc meets the obstacle's side at x = 7 cells - radius.
            let expected = (7.0 * 0.07 - 0.0355 - 2.5 * 0.07) / Robot::EPUCK.max_speed();
            assert!((first - expected).abs() < 0.1, "{first} vs {expected}");
            assert!(run.contacts.iter().any(|contact| contact.cell.0 == 7));
            assert!(run.samples.iter().any(|sample| sample.touching));
        }
    }

    #[test]
    fn replanning_recovers_from_an_injected_slip() {
        let (width, height, cells) = room();
        let slip = Slip {
            time: 1.0,
            dx: 0.0,
            dy: 0.02,
            dtheta: 0.4,
        };
        let with = Options {
            slips: vec![slip],
            ..ideal()
        };
        let recovered = simulate(width, height, &cells, (2, 2), (13, 2), &with).unwrap();
        assert_eq!(recovered.outcome, Outcome::Reached);
        assert!(recovered.summary.final_error < 0.001);
        let without = Options {
            controller: Controller {
                replan_every: 0,
                ..Controller::default()
            },
            ..with
        };
        let lost = simulate(width, height, &cells, (2, 2), (13, 2), &without).unwrap();
        assert_ne!(lost.outcome, Outcome::Reached);
        assert!(lost.summary.final_error > 0.05, "{:?}", lost.summary);
    }

    #[test]
    fn a_robot_off_the_goal_centre_drives_there_once_more() {
        let (width, height, cells) = room();
        let ideal_run = simulate(width, height, &cells, (2, 2), (13, 2), &ideal()).unwrap();
        // A kick sideways in the last move, unseen by the encoders.
        let late = Slip {
            time: ideal_run.summary.travel_time - 0.2,
            dx: 0.0,
            dy: 0.015,
            dtheta: 0.0,
        };
        let options = Options {
            slips: vec![late],
            ..ideal()
        };
        let run = simulate(width, height, &cells, (2, 2), (13, 2), &options).unwrap();
        assert_eq!(run.outcome, Outcome::Reached);
        assert!(run.summary.final_error < 0.001, "{:?}", run.summary);
        assert_eq!(run.summary.moves, ideal_run.summary.moves + 1);
        assert_eq!(run.fixes.len(), ideal_run.fixes.len() + 1);
    }

    #[test]
    fn noise_makes_the_odometry_drift() {
        let (width, height, cells) = room();
        let options = Options {
            noise: Noise::preset("high").unwrap(),
            controller: Controller {
                replan_every: 0,
                ..Controller::default()
            },
            ..Options::default()
        };
        let run = simulate(width, height, &cells, (2, 2), (13, 8), &options).unwrap();
        assert!(run.summary.drift_final > 0.001, "{:?}", run.summary);
        assert_ne!(run.wheels.left_radius, Robot::EPUCK.wheel_radius);
    }

    #[test]
    fn no_route_ends_the_run() {
        let (width, height, cells) = map("WWWWWWWW\nW..W...W\nW..W...W\nWWWWWWWW");
        let run = simulate(width, height, &cells, (1, 1), (5, 1), &ideal()).unwrap();
        assert_eq!(run.outcome, Outcome::NoRoute);
        assert_eq!(run.samples.len(), 1);
        assert!(run.plans.is_empty());
    }

    #[test]
    fn bad_parameters_are_errors() {
        let (width, height, cells) = room();
        let bad_time = Options {
            max_time: 0.0,
            ..ideal()
        };
        assert!(simulate(width, height, &cells, (2, 2), (13, 8), &bad_time).is_err());
        let bad_route = Options {
            route: Some(vec![(2, 2), (3, 3)]),
            ..ideal()
        };
        assert!(simulate(width, height, &cells, (2, 2), (13, 8), &bad_route).is_err());
        assert!(matches!(
            simulate(width, height, &cells, (0, 0), (13, 8), &ideal()),
            Err(Error::Blocked { .. })
        ));
    }

    #[test]
    fn runs_of_many_seeds_keep_their_order() {
        let (width, height, cells) = room();
        let options = Options::default();
        let runs =
            simulate_many(width, height, &cells, (2, 2), (13, 8), &options, &[3, 1]).unwrap();
        assert_eq!(runs.iter().map(|run| run.seed).collect::<Vec<_>>(), [3, 1]);
        let single = simulate(
            width,
            height,
            &cells,
            (2, 2),
            (13, 8),
            &Options { seed: 1, ..options },
        )
        .unwrap();
        assert_eq!(runs[1], single);
    }

    #[test]
    fn polyline_distance_measures_the_nearest_segment() {
        let line = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0)];
        assert!((distance_to_polyline((0.5, 0.2), &line) - 0.2).abs() < 1e-12);
        assert!((distance_to_polyline((1.3, 0.5), &line) - 0.3).abs() < 1e-12);
        assert!((distance_to_polyline((-1.0, 0.0), &line) - 1.0).abs() < 1e-12);
    }
}
