//! The world's side of a run: the true pose, the wheels, the walls and the camera,
//! stepped period by period while the [`Navigator`] drives.

use super::controller::{Command, Phase};
use super::movers::Mover;
use super::navigator::{Action, Finish, Navigator};
use super::noise::{Slip, Streams};
use super::record::{Contact, Fix, Outcome, Run, Sample, Summary, TrueWheels};
use super::robot::{arc_step, wrap_angle, Pose};
use super::world::{Overlap, World};
use super::{centre, Options};
use crate::error::Error;
use crate::grid::Grid;
use crate::lattice::Point;

/// The most fixes and contacts a run records (the summary counts them all).
const MAX_EVENTS: usize = 1 << 16;

/// Longest stretch a wheel rolls in one physics sub-step, metres: collisions are
/// checked at least this finely.
const SUBSTEP: f64 = 0.0005;

/// The samples of a run, at most `cap` of them (one per control period until then)
/// and the state at the end: when full, every other one is dropped and from then on
/// only every `stride`-th period is kept, so memory stays bounded however long the run
/// lasts.
struct Trajectory {
    samples: Vec<Sample>,
    cap: usize,
    stride: u64,
    periods: u64,
}

impl Trajectory {
    fn new(cap: usize) -> Trajectory {
        Trajectory {
            samples: Vec::new(),
            cap: cap.max(2),
            stride: 1,
            periods: 0,
        }
    }

    /// The sample of the next period, kept if its period is on the stride.
    fn push(&mut self, sample: Sample) {
        if self.periods % self.stride == 0 {
            if self.samples.len() == self.cap {
                // Kept samples are periods 0, s, 2s, …: the even ones are those of 2s.
                let mut index = 0;
                self.samples.retain(|_| {
                    index += 1;
                    index % 2 == 1
                });
                self.stride *= 2;
            }
            if self.periods % self.stride == 0 {
                self.samples.push(sample);
            }
        }
        self.periods += 1;
    }

    /// Marks the last kept sample as touching: it stands for the periods until the
    /// next one.
    fn touched(&mut self) {
        if let Some(sample) = self.samples.last_mut() {
            sample.touching = true;
        }
    }

    /// The samples with `last`, the state at the end, after them.
    fn finish(mut self, last: Sample) -> Vec<Sample> {
        self.samples.push(last);
        self.samples
    }
}

/// The world's side of a run in progress: the true pose, the wheels, the walls, the
/// camera, and the record.
pub(super) struct Simulation<'a> {
    goal: Point,
    /// The map as the camera would see it without moving obstacles.
    cells: Vec<u8>,
    options: &'a Options,
    world: World,
    streams: Streams,
    wheels: TrueWheels,
    pose: Pose,
    /// The wheels' shaft angles, radians.
    shafts: [f64; 2],
    navigator: Navigator,
    /// Whether the disc touched the map's walls and obstacles, and each moving
    /// obstacle, in the last sub-step: a contact begins when one starts touching.
    touching_cells: bool,
    touching_movers: Vec<bool>,
    time: f64,
    trajectory: Trajectory,
    /// Periods sampled for the summary (all of them, whatever the trajectory keeps).
    periods: u64,
    fixes: Vec<Fix>,
    contacts: Vec<Contact>,
    summary: Summary,
    deviation_sum: f64,
    next_slip: usize,
    slips: Vec<Slip>,
}

impl<'a> Simulation<'a> {
    /// The run of `navigator` on `grid`, keeping at most `samples` samples.
    pub(super) fn new(
        grid: &Grid<'_>,
        goal: Point,
        options: &'a Options,
        (navigator, movers): (Navigator, Vec<Mover>),
        samples: usize,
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
        let mover_count = movers.len();
        Simulation {
            goal,
            cells: grid.cells().to_vec(),
            options,
            world: World::new(grid, robot.radius()).with_movers(movers),
            streams,
            wheels,
            pose: navigator.estimate(),
            shafts: [0.0; 2],
            navigator,
            touching_cells: false,
            touching_movers: vec![false; mover_count],
            time: 0.0,
            trajectory: Trajectory::new(samples),
            periods: 0,
            fixes: Vec::new(),
            contacts: Vec::new(),
            summary: Summary::default(),
            deviation_sum: 0.0,
            next_slip: 0,
            slips,
        }
    }

    pub(super) fn run(&mut self) -> Result<Outcome, Error> {
        self.summary.planned_length = polyline_length(self.navigator.polyline());
        // The disc may not fit its start cell (a 71 mm e-puck in 70 mm cells by a wall).
        self.push_out_of_walls();
        self.navigator.encoders(self.readings());
        if !self.world.movers().is_empty() && self.navigator.finish().is_none() {
            // The camera sees where the obstacles stand before the first move.
            let measured = self.camera();
            self.navigator.fix(measured, 0.0)?;
        }
        let period = self.options.controller.control_period;
        let mut period_index: u64 = 0;
        loop {
            crate::cancel::check()?;
            self.time = period_index as f64 * period;
            if self.time > self.options.max_time {
                return Ok(Outcome::Timeout);
            }
            if !self.world.movers().is_empty() {
                // The obstacles move on: one that reaches the robot touches it, and the
                // robot leaves it as it drives (they do not push it through walls).
                self.world.set_time(self.time);
                self.touch((self.pose.x, self.pose.y), self.time);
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
            Finish::Blocked => Outcome::Blocked,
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

    /// The overhead camera's measurement of the true pose; among moving obstacles it
    /// shows the navigator the map with the cells they cover, all but the robot's own
    /// cell and the goal.
    fn camera(&mut self) -> Pose {
        let measured = self.measure();
        if !self.world.movers().is_empty() {
            let mut seen = self.cells.clone();
            let (width, height) = (self.world.width(), self.world.height());
            let mut covered = Vec::new();
            for mover in self.world.movers() {
                mover.cells(
                    self.time,
                    self.world.cell_size(),
                    (width, height),
                    &mut covered,
                );
            }
            for cell in covered {
                seen[cell] = 2;
            }
            let (x, y) = self.world.cell_of(measured.x, measured.y);
            let robot = (x >= 0 && y >= 0 && (x as usize) < width && (y as usize) < height)
                .then(|| y as usize * width + x as usize);
            let goal = self.goal.1 * width + self.goal.0;
            for cell in robot.into_iter().chain([goal]) {
                seen[cell] = self.cells[cell];
            }
            // Shapes and codes are the map's, and the goal is kept free: this cannot fail.
            if self.navigator.observe(&seen).is_err() {
                debug_assert!(false, "the camera's map was refused");
            }
        }
        measured
    }

    /// The camera's measurement of the true pose, recorded as a fix.
    fn measure(&mut self) -> Pose {
        let noise = self.options.noise;
        let camera = &mut self.streams.camera;
        let measured = Pose {
            x: self.pose.x + noise.camera_position * camera.normal(),
            y: self.pose.y + noise.camera_position * camera.normal(),
            theta: self.pose.theta + noise.camera_heading * camera.normal(),
        };
        if self.fixes.len() < MAX_EVENTS {
            self.fixes.push(Fix {
                time: self.time,
                pose: self.pose,
                measured,
                cell: self.world.cell_of(measured.x, measured.y),
            });
        }
        measured
    }

    fn push_out_of_walls(&mut self) {
        let at = (self.pose.x, self.pose.y);
        if self.world.overlap(at.0, at.1).is_some() {
            self.touch(at, self.time);
            if let Some((x, y)) = self.world.push_out(at) {
                self.pose.x = x;
                self.pose.y = y;
            }
        }
    }

    /// Notes what the disc centred `at` touches at `time`: a contact begins with the
    /// map or with each moving obstacle that was not touched in the last sub-step.
    /// Returns whether it touches the map, and whether it touches a moving obstacle.
    fn touch(&mut self, at: (f64, f64), time: f64) -> (bool, bool) {
        let cells = self.world.cell_overlap(at.0, at.1);
        if let Some(overlap) = cells {
            if !self.touching_cells {
                self.record_contact(time, overlap);
            }
        }
        self.touching_cells = cells.is_some();
        let mut movers = false;
        for index in 0..self.touching_movers.len() {
            let overlap = self.world.mover_overlap(index, at.0, at.1);
            if let Some(overlap) = overlap {
                if !self.touching_movers[index] {
                    self.record_contact(time, overlap);
                }
                movers = true;
            }
            self.touching_movers[index] = overlap.is_some();
        }
        (cells.is_some(), movers)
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

    /// A contact beginning: with the map's walls and obstacles, or (counted apart) a
    /// moving obstacle.
    fn record_contact(&mut self, time: f64, overlap: Overlap) {
        if overlap.mover.is_some() {
            self.summary.mover_contacts += 1;
        } else {
            self.summary.contacts += 1;
            self.summary.first_contact.get_or_insert(time);
        }
        if self.contacts.len() == MAX_EVENTS {
            return;
        }
        self.contacts.push(Contact {
            time,
            position: (self.pose.x, self.pose.y),
            cell: overlap.cell,
            mover: overlap.mover,
        });
    }

    /// Records the state at the start of a period with the command that follows.
    fn sample(&mut self, command: Command) {
        let sample = self.state(command);
        self.trajectory.push(sample);
    }

    /// The state at the start of a period with the command that follows, its
    /// deviation and drift added to the summary.
    fn state(&mut self, command: Command) -> Sample {
        self.periods += 1;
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
        Sample {
            time: self.time,
            pose: self.pose,
            estimate,
            wheels: [command.left, command.right],
            phase: command.phase,
            touching: false,
        }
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
            let to = (moved.x, moved.y);
            let (position, _) = self.world.resolve(from, to, self.options.contact);
            self.summary.distance += (position.0 - from.0).hypot(position.1 - from.1);
            self.pose = Pose {
                x: position.0,
                y: position.1,
                theta: moved.theta,
            };
            let time = self.time + (index + 1) as f64 / substeps as f64 * period;
            let (cells, movers) = self.touch(to, time);
            touched_now |= cells || movers;
            if cells {
                self.summary.contact_time += period / substeps as f64;
            }
            if movers {
                self.summary.mover_contact_time += period / substeps as f64;
            }
        }
        self.shafts[0] += left;
        self.shafts[1] += right;
        if touched_now {
            self.trajectory.touched();
        }
        match command.phase {
            Phase::Turn => {
                self.summary.turning_time += period;
                self.summary.turning_deg += (self.pose.theta - heading_before).abs().to_degrees();
            }
            Phase::Drive => self.summary.driving_time += period,
            Phase::Idle => {
                if self.navigator.waiting() {
                    self.summary.waiting_time += period;
                }
            }
        }
    }

    pub(super) fn finish(mut self, outcome: Outcome) -> Run {
        let last = self.state(Command {
            left: 0.0,
            right: 0.0,
            phase: Phase::Idle,
        });
        let estimate = self.navigator.estimate();
        let summary = &mut self.summary;
        summary.travel_time = self.time;
        summary.rotations = self.navigator.rotations();
        summary.moves = self.navigator.moves();
        summary.plans = self.navigator.plan_count();
        summary.deviation_mean = self.deviation_sum / self.periods as f64;
        let (goal_x, goal_y) = centre(self.goal, self.world.cell_size());
        summary.final_error = (self.pose.x - goal_x).hypot(self.pose.y - goal_y);
        summary.drift_final = estimate.distance(&self.pose);
        summary.heading_drift_final = wrap_angle(estimate.theta - self.pose.theta)
            .abs()
            .to_degrees();
        Run {
            outcome,
            seed: self.options.seed,
            samples: self.trajectory.finish(last),
            plans: self.navigator.plans().to_vec(),
            planned: self.navigator.planned(),
            fixes: self.fixes,
            contacts: self.contacts,
            wheels: self.wheels,
            summary: self.summary,
            movers: self.world.movers().to_vec(),
        }
    }
}

fn polyline_length(points: &[(f64, f64)]) -> f64 {
    points
        .windows(2)
        .map(|pair| (pair[1].0 - pair[0].0).hypot(pair[1].1 - pair[0].1))
        .sum()
}

/// Distance from `point` to the nearest segment of the polyline (to its one point when
/// it has one).
pub(super) fn distance_to_polyline(point: (f64, f64), points: &[(f64, f64)]) -> f64 {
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
