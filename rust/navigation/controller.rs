//! The paper's controller: rotate in place to the heading of the next cell, then drive
//! to its centre, measuring with the wheel encoders only.
//!
//! Each control period the [`Driver`] reads the odometry's estimated pose and the
//! target (the next cell's centre) and sets the two wheel speeds:
//!
//! 1. at the start of a move, when the bearing of the target differs from the
//!    estimated heading by more than `turn_threshold`, the robot **rotates in place**
//!    (counted as a rotation) at up to `turn_speed` until the error is below
//!    `turn_tolerance`; a smaller error is left to the steering of step 2;
//! 2. it then **drives** towards the target at up to `drive_speed`, steering the
//!    remaining bearing error away with a time constant `steer_time` (no steering in
//!    the last `steer_distance`, where the bearing is ill-defined);
//! 3. the move ends when the target is no more than `position_tolerance` ahead. If the
//!    robot then stands more than `lateral_tolerance` off the target, it turns towards
//!    it again (a rotation too) and drives the rest.
//!
//! The speed of a turn or a drive is the highest that covers what is left in a whole
//! number of periods, so that the move lands on its target at the end of a period: the
//! e-puck's stepper motors change speed from one control step to the next (Webots gives
//! its motors no acceleration limit).

use super::robot::{wrap_angle, Pose, Robot};
use crate::error::Error;
use std::f64::consts::PI;

/// The controller's parameters. The defaults are chosen, not taken from the paper,
/// except `replan_every` (its N = 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controller {
    /// Moves between two camera fixes and replans; 0 never replans.
    pub replan_every: usize,
    /// Wheel speed when driving, rad/s (default the e-puck's top speed, 6.28).
    pub drive_speed: f64,
    /// Wheel speed when rotating in place, rad/s (default half the top speed).
    pub turn_speed: f64,
    /// Control period, seconds (default 32 ms, a usual Webots step for the e-puck).
    pub control_period: f64,
    /// Heading error above which a move starts with a rotation in place, radians (10°:
    /// the route's turns are multiples of 45°, smaller errors are drift, steered away).
    pub turn_threshold: f64,
    /// Heading error that ends a rotation in place, radians (0.5°).
    pub turn_tolerance: f64,
    /// Distance ahead of the target that ends a move, metres (0.25 mm, two encoder steps
    /// of the e-puck's wheel).
    pub position_tolerance: f64,
    /// Sideways offset from the target above which the robot turns to it again, metres
    /// (5 mm).
    pub lateral_tolerance: f64,
    /// Time constant of the steering while driving, seconds (0.2 s).
    pub steer_time: f64,
    /// Distance to the target below which the robot stops steering, metres (1 cm).
    pub steer_distance: f64,
}

impl Default for Controller {
    fn default() -> Self {
        Controller {
            replan_every: 5,
            drive_speed: Robot::EPUCK.max_wheel_speed,
            turn_speed: Robot::EPUCK.max_wheel_speed / 2.0,
            control_period: 0.032,
            turn_threshold: 10.0 * PI / 180.0,
            turn_tolerance: 0.5 * PI / 180.0,
            position_tolerance: 0.00025,
            lateral_tolerance: 0.005,
            steer_time: 0.2,
            steer_distance: 0.01,
        }
    }
}

impl Controller {
    /// Checks every parameter, the speeds against the robot's top wheel speed.
    ///
    /// # Errors
    /// [`Error::Parameter`] naming the bad parameter.
    pub fn validate(&self, robot: &Robot) -> Result<(), Error> {
        let values = [
            ("drive speed", self.drive_speed),
            ("turn speed", self.turn_speed),
            ("control period", self.control_period),
            ("turn threshold", self.turn_threshold),
            ("turn tolerance", self.turn_tolerance),
            ("position tolerance", self.position_tolerance),
            ("lateral tolerance", self.lateral_tolerance),
            ("steer time", self.steer_time),
            ("steer distance", self.steer_distance),
        ];
        for (name, value) in values {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::Parameter(format!(
                    "the controller's {name} must be a positive finite number, not {value}"
                )));
            }
        }
        for (name, value) in [
            ("drive speed", self.drive_speed),
            ("turn speed", self.turn_speed),
        ] {
            if value > robot.max_wheel_speed {
                return Err(Error::Parameter(format!(
                    "the {name} {value} rad/s exceeds the robot's top wheel speed {} rad/s",
                    robot.max_wheel_speed
                )));
            }
        }
        if self.turn_tolerance > self.turn_threshold {
            return Err(Error::Parameter(format!(
                "the turn tolerance ({}°) must not exceed the turn threshold ({}°)",
                self.turn_tolerance.to_degrees(),
                self.turn_threshold.to_degrees()
            )));
        }
        if self.lateral_tolerance < self.position_tolerance {
            return Err(Error::Parameter(
                "the lateral tolerance must not be below the position tolerance".to_string(),
            ));
        }
        Ok(())
    }
}

/// What the robot is doing in a control period.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Standing still (before the start, after the end).
    Idle = 0,
    /// Rotating in place.
    Turn = 1,
    /// Driving towards the target.
    Drive = 2,
}

/// The wheel speeds of one control period, rad/s, and what they do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    /// Left wheel, rad/s (positive forwards).
    pub left: f64,
    /// Right wheel, rad/s.
    pub right: f64,
    /// Turning or driving.
    pub phase: Phase,
}

/// The driver's answer for a control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Step {
    /// Set these wheel speeds for one period.
    Wheels(Command),
    /// The target is reached: the move is over.
    Arrived,
}

/// The controller's state over one move.
#[derive(Clone, Debug)]
pub struct Driver {
    controller: Controller,
    robot: Robot,
    phase: Phase,
    /// Rotations in place begun so far.
    pub rotations: usize,
}

impl Driver {
    /// A driver for `robot` (its nominal constants), standing before its first move.
    pub fn new(controller: Controller, robot: Robot) -> Driver {
        Driver {
            controller,
            robot,
            phase: Phase::Idle,
            rotations: 0,
        }
    }

    /// Begins a new move.
    pub fn start_move(&mut self) {
        self.phase = Phase::Idle;
    }

    /// The command for one control period from the estimated pose towards `target`
    /// (map frame, metres).
    pub fn step(&mut self, estimate: &Pose, target: (f64, f64)) -> Step {
        let c = &self.controller;
        let (dx, dy) = (target.0 - estimate.x, target.1 - estimate.y);
        let distance = dx.hypot(dy);
        let error = wrap_angle(dy.atan2(dx) - estimate.theta);
        // Phase changes happen within the period; three cover every sequence.
        for _ in 0..4 {
            match self.phase {
                Phase::Idle => {
                    if distance <= c.position_tolerance {
                        return Step::Arrived;
                    }
                    self.phase = if error.abs() > c.turn_threshold {
                        self.rotations += 1;
                        Phase::Turn
                    } else {
                        Phase::Drive
                    };
                }
                Phase::Turn => {
                    if error.abs() <= c.turn_tolerance {
                        self.phase = Phase::Drive;
                        continue;
                    }
                    return Step::Wheels(self.rotate(error));
                }
                Phase::Drive => {
                    let (cos, sin) = (estimate.theta.cos(), estimate.theta.sin());
                    let ahead = dx * cos + dy * sin;
                    if ahead <= c.position_tolerance {
                        if distance <= c.lateral_tolerance {
                            return Step::Arrived;
                        }
                        self.rotations += 1;
                        self.phase = Phase::Turn;
                        continue;
                    }
                    return Step::Wheels(self.drive(ahead, distance, error));
                }
            }
        }
        debug_assert!(false, "the driver changed phase more than three times");
        Step::Arrived
    }

    /// Rotation in place by `error` radians, at the speed that lands on it at the end of
    /// a whole number of periods (or at the top speed when that lands within tolerance).
    fn rotate(&self, error: f64) -> Command {
        let c = &self.controller;
        let top = 2.0 * self.robot.wheel_radius * c.turn_speed / self.robot.axle;
        let periods = periods(error.abs() - c.turn_tolerance, top * c.control_period);
        let rate = (error / (periods * c.control_period)).clamp(-top, top);
        // θ' = (v_L − v_R) / B: a positive rate drives the left wheel forwards.
        let wheel = rate * self.robot.axle / (2.0 * self.robot.wheel_radius);
        Command {
            left: wheel,
            right: -wheel,
            phase: Phase::Turn,
        }
    }

    /// Driving `ahead` metres with a bearing `error`, at the speed that lands on the
    /// target at the end of a whole number of periods (or at the top speed when that
    /// lands within tolerance).
    fn drive(&self, ahead: f64, distance: f64, error: f64) -> Command {
        let c = &self.controller;
        let radius = self.robot.wheel_radius;
        let rate = if distance > c.steer_distance {
            error / c.steer_time
        } else {
            0.0
        };
        // Half the top speed at least is kept for driving forwards.
        let limit = c.drive_speed / 2.0;
        let steer = (rate * self.robot.axle / (2.0 * radius)).clamp(-limit, limit);
        let top = (c.drive_speed - steer.abs()) * radius * c.control_period;
        let periods = periods(ahead - c.position_tolerance, top);
        let forward =
            (ahead / (periods * c.control_period * radius)).min(top / c.control_period / radius);
        Command {
            left: forward + steer,
            right: forward - steer,
            phase: Phase::Drive,
        }
    }
}

/// The fewest periods that cover `amount` at no more than `per_period` each (at least
/// 1). Callers pass what is left less the tolerance, so that a move a hair longer than
/// a whole number of periods at top speed does not take one period more.
fn periods(amount: f64, per_period: f64) -> f64 {
    (amount / per_period).ceil().max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::navigation::robot::arc_step;

    #[test]
    fn a_target_to_the_side_starts_with_a_rotation() {
        let mut driver = Driver::new(Controller::default(), Robot::EPUCK);
        let step = driver.step(&Pose::default(), (0.0, 0.07));
        let Step::Wheels(command) = step else {
            panic!("{step:?}")
        };
        assert_eq!(command.phase, Phase::Turn);
        // +y is a right turn on the map image: θ must grow, the left wheel leads.
        assert!(command.left > 0.0 && command.right < 0.0);
        let half = Robot::EPUCK.max_wheel_speed / 2.0;
        assert!(
            command.left > 0.9 * half && command.left <= half,
            "{command:?}"
        );
        assert_eq!(driver.rotations, 1);
    }

    #[test]
    fn an_ideal_robot_lands_on_the_target() {
        let robot = Robot::EPUCK;
        let controller = Controller::default();
        let mut driver = Driver::new(controller, robot);
        let mut pose = Pose::default();
        let target = (0.07, 0.07);
        let mut periods = 0;
        while let Step::Wheels(command) = driver.step(&pose, target) {
            let dt = controller.control_period;
            pose = arc_step(
                pose,
                command.left * dt * robot.wheel_radius,
                command.right * dt * robot.wheel_radius,
                robot.axle,
            );
            periods += 1;
            assert!(periods < 100);
        }
        let error = (pose.x - 0.07).hypot(pose.y - 0.07);
        assert!(error <= controller.position_tolerance, "{pose:?}");
        assert_eq!(driver.rotations, 1);
    }

    #[test]
    fn speeds_above_the_top_speed_are_refused() {
        let fast = Controller {
            drive_speed: 7.0,
            ..Controller::default()
        };
        assert!(fast.validate(&Robot::EPUCK).is_err());
        assert!(Controller::default().validate(&Robot::EPUCK).is_ok());
    }
}
