//! What a run records: samples of the robot's state, plans, camera fixes, contacts and
//! the summary measures.

use super::controller::Phase;
use super::movers::Mover;
use super::robot::Pose;
use crate::lattice::Point;
use crate::metrics::Metrics;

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
    /// Among moving obstacles, no route was left for the waiting time.
    Blocked,
    /// The simulated time ran out.
    Timeout,
}

impl Outcome {
    /// `reached`, `missed`, `no route`, `blocked` or `timeout`.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Reached => "reached",
            Outcome::Missed => "missed",
            Outcome::NoRoute => "no route",
            Outcome::Blocked => "blocked",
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
    /// The variant's shading was dropped for this plan (docs/model.md §3).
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

/// The start of a contact with a wall, an obstacle or a moving obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Simulated seconds.
    pub time: f64,
    /// The robot's centre, metres.
    pub position: (f64, f64),
    /// The solid cell touched (outside the map when a coordinate is out of range; the
    /// cell of its top-left corner for a moving obstacle).
    pub cell: (i64, i64),
    /// The moving obstacle touched (its index in [`Run::movers`]), if it was one.
    pub mover: Option<usize>,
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
    /// Contacts with walls or obstacles of the map (each begins when the disc starts
    /// touching).
    pub contacts: usize,
    /// Contacts with moving obstacles, counted apart.
    pub mover_contacts: usize,
    /// Seconds spent touching moving obstacles.
    pub mover_contact_time: f64,
    /// Seconds spent waiting for a route among moving obstacles.
    pub waiting_time: f64,
    /// Time of the first contact, seconds.
    pub first_contact: Option<f64>,
    /// Seconds spent touching walls or obstacles of the map.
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
    /// The moving obstacles of the run: those given, then the walkers.
    pub movers: Vec<Mover>,
    /// The measures.
    pub summary: Summary,
}
