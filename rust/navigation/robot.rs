//! The differential-drive robot: its constants, its kinematics and its wheel encoders.
//!
//! **Frame.** Poses are `(x, y, θ)` in the map frame: metres, x along the columns, y
//! along the rows (downwards in the map image), origin at the map's top-left corner, so
//! cell `(x, y)` has its centre at `((x + ½)·c, (y + ½)·c)` for a cell size `c`. θ is
//! the heading in radians from +x towards +y. Seen from above with y downwards the frame
//! is mirrored, so a left turn (counter-clockwise in the map image) *lowers* θ.
//!
//! **Kinematics.** With the wheels' contact points moving by `s_L` and `s_R` over one
//! step and an axle of length `B`, the robot turns by `Δθ = (s_L − s_R) / B` and its
//! centre moves along a circular arc of length `(s_L + s_R) / 2`. [`arc_step`] applies
//! that arc exactly (no integration error for wheels at constant speed over the step).
//!
//! **Encoders.** Each wheel's encoder reads its shaft angle rounded to the nearest of
//! `encoder_steps` steps per turn, as Webots' e-puck position sensors do (resolution
//! 2π/1000 rad). The odometry ([`super::Navigator::encoders`]) turns those readings
//! into an estimated pose with the *nominal* radius and axle, by the same arc.

use crate::error::Error;
use std::f64::consts::{PI, TAU};

/// A pose in the map frame: metres and radians (see the module notes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    /// Metres along the columns.
    pub x: f64,
    /// Metres along the rows (downwards in the map image).
    pub y: f64,
    /// Heading, radians from +x towards +y.
    pub theta: f64,
}

impl Pose {
    /// Distance between the centres of two poses, metres.
    pub fn distance(&self, other: &Pose) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

/// The e-puck's top wheel speed, rad/s: the documented 6.28 of its motors (Webots'
/// `maxVelocity`), not 2π itself.
#[allow(clippy::approx_constant)]
const EPUCK_TOP_WHEEL_SPEED: f64 = 6.28;

/// The constants of a differential-drive robot. [`Robot::EPUCK`] is the default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Robot {
    /// Wheel radius, metres.
    pub wheel_radius: f64,
    /// Distance between the wheels' contact points, metres.
    pub axle: f64,
    /// Encoder steps per wheel turn.
    pub encoder_steps: u32,
    /// Top wheel speed, radians per second.
    pub max_wheel_speed: f64,
    /// Diameter of the robot's round body, metres (its footprint for collisions).
    pub diameter: f64,
}

impl Robot {
    /// The e-puck of GCtronic/EPFL as Webots models it: wheel radius 20.5 mm, axle
    /// 52 mm, 1000 encoder steps per wheel turn (its stepper motors), top wheel speed
    /// 6.28 rad/s (12.9 cm/s), body diameter 71 mm.
    pub const EPUCK: Robot = Robot {
        wheel_radius: 0.0205,
        axle: 0.052,
        encoder_steps: 1000,
        max_wheel_speed: EPUCK_TOP_WHEEL_SPEED,
        diameter: 0.071,
    };

    /// Radius of the body, metres.
    pub fn radius(&self) -> f64 {
        self.diameter / 2.0
    }

    /// Radians of one encoder step.
    pub fn encoder_resolution(&self) -> f64 {
        TAU / f64::from(self.encoder_steps)
    }

    /// Top speed driving straight, metres per second.
    pub fn max_speed(&self) -> f64 {
        self.max_wheel_speed * self.wheel_radius
    }

    /// Checks that every constant is positive and finite.
    ///
    /// # Errors
    /// [`Error::Parameter`] naming the bad constant.
    pub fn validate(&self) -> Result<(), Error> {
        let values = [
            ("wheel radius", self.wheel_radius),
            ("axle", self.axle),
            ("top wheel speed", self.max_wheel_speed),
            ("body diameter", self.diameter),
        ];
        for (name, value) in values {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::Parameter(format!(
                    "the robot's {name} must be a positive finite number, not {value}"
                )));
            }
        }
        if self.encoder_steps == 0 {
            return Err(Error::Parameter(
                "the robot's encoders need at least 1 step per wheel turn".to_string(),
            ));
        }
        Ok(())
    }
}

impl Default for Robot {
    fn default() -> Self {
        Robot::EPUCK
    }
}

/// The pose after the wheels' contact points moved by `left` and `right` metres along
/// an exact circular arc, on an axle of `axle` metres.
///
/// ```
/// use caplan::navigation::{arc_step, Pose};
/// // Both wheels 10 cm forward: a straight line.
/// let pose = arc_step(Pose::default(), 0.1, 0.1, 0.052);
/// assert!((pose.x - 0.1).abs() < 1e-12 && pose.y.abs() < 1e-12);
/// ```
pub fn arc_step(pose: Pose, left: f64, right: f64, axle: f64) -> Pose {
    let turn = (left - right) / axle;
    let length = (left + right) / 2.0;
    // The chord of the arc: length · sin(Δθ/2) / (Δθ/2), along the mean heading.
    let half = turn / 2.0;
    let chord = if half.abs() < 1e-9 {
        length * (1.0 - half * half / 6.0)
    } else {
        length * half.sin() / half
    };
    let mean = pose.theta + half;
    Pose {
        x: pose.x + chord * mean.cos(),
        y: pose.y + chord * mean.sin(),
        theta: pose.theta + turn,
    }
}

/// An angle brought into `(-π, π]`.
pub fn wrap_angle(angle: f64) -> f64 {
    let wrapped = (angle + PI).rem_euclid(TAU) - PI;
    if wrapped <= -PI {
        wrapped + TAU
    } else {
        wrapped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposite_wheels_turn_in_place() {
        // The left wheel forward and the right one back: θ grows (a right turn on the
        // map image), the centre stays.
        let quarter = PI / 2.0 * 0.052 / 2.0;
        let pose = arc_step(Pose::default(), quarter, -quarter, 0.052);
        assert!(pose.x.abs() < 1e-15 && pose.y.abs() < 1e-15);
        assert!((pose.theta - PI / 2.0).abs() < 1e-12);
    }

    #[test]
    fn arcs_compose_exactly() {
        // A quarter circle of radius 0.2 m in one step or in a thousand lands the same.
        let axle = 0.052;
        let radius = 0.2;
        let angle = PI / 2.0;
        let (left, right) = ((radius + axle / 2.0) * angle, (radius - axle / 2.0) * angle);
        let once = arc_step(Pose::default(), left, right, axle);
        let mut many = Pose::default();
        for _ in 0..1000 {
            many = arc_step(many, left / 1000.0, right / 1000.0, axle);
        }
        assert!((once.x - radius).abs() < 1e-12, "{once:?}");
        assert!((once.y - radius).abs() < 1e-12, "{once:?}");
        assert!(once.distance(&many) < 1e-12);
        assert!((once.theta - many.theta).abs() < 1e-12);
    }

    #[test]
    fn wrapped_angles_stay_in_range() {
        for angle in [-7.0, -PI, -1.0, 0.0, 1.0, PI, 4.0, 100.0] {
            let wrapped = wrap_angle(angle);
            assert!(wrapped > -PI - 1e-12 && wrapped <= PI + 1e-12, "{angle}");
            assert!(((angle - wrapped) / TAU - ((angle - wrapped) / TAU).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn the_epuck_is_valid_and_a_zero_axle_is_not() {
        assert!(Robot::EPUCK.validate().is_ok());
        assert!((Robot::EPUCK.max_speed() - 0.12874).abs() < 1e-5);
        let bad = Robot {
            axle: 0.0,
            ..Robot::EPUCK
        };
        assert!(bad.validate().unwrap_err().to_string().contains("axle"));
    }
}
