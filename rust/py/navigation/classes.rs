//! The parameters of navigation as frozen Python classes with the core's defaults:
//! `Robot`, `Noise` and `Controller`, in the units Python users write (metres, seconds,
//! and degrees where the core keeps radians).

use super::super::convert::Keywords;
use crate::navigation::{Controller, Noise, Robot};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A frozen class of named numbers: a keyword constructor whose missing fields take the
/// values of `$default` (checked by the type's `check`), a getter per field,
/// `to_dict()`, `replace(**changes)`, equality and a `repr`.
macro_rules! value_class {
    (
        $(#[$doc:meta])*
        $name:ident as $python:literal, default $default:expr,
        { $($(#[$field_doc:meta])* $field:ident: $kind:ty),+ $(,)? }
        $(extra { $($extra:tt)* })?
    ) => {
        $(#[$doc])*
        #[pyclass(name = $python, module = "caplan._core", frozen, eq, get_all, from_py_object)]
        #[derive(Clone, Debug, PartialEq)]
        pub struct $name {
            $($(#[$field_doc])* pub $field: $kind),+
        }

        #[pymethods]
        impl $name {
            #[new]
            #[pyo3(signature = (**fields))]
            fn new(fields: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
                let known = [$(stringify!($field)),+];
                let given = Keywords::new(fields, &known, $python)?;
                let default: $name = $default;
                let value = $name {
                    $($field: given.get(stringify!($field))?.unwrap_or(default.$field)),+
                };
                value.check()?;
                Ok(value)
            }

            /// The fields as a plain dict.
            pub fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                let dict = PyDict::new(py);
                $(dict.set_item(stringify!($field), self.$field)?;)+
                Ok(dict)
            }

            /// A copy with the fields of `changes` replaced (checked as when made).
            #[pyo3(signature = (**changes))]
            fn replace(&self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
                let fields = self.to_dict(py)?;
                if let Some(changes) = changes {
                    for (key, value) in changes.iter() {
                        let key: String = key.extract()?;
                        if !fields.contains(&key)? {
                            return Err(PyTypeError::new_err(format!(
                                concat!("unknown ", $python, " field {:?}"), key
                            )));
                        }
                        fields.set_item(key, value)?;
                    }
                }
                let made = py.get_type::<$name>().call((), Some(&fields))?;
                Ok(made.cast::<$name>()?.get().clone())
            }

            fn __repr__(&self) -> String {
                let fields: Vec<String> =
                    vec![$(format!("{}={:?}", stringify!($field), self.$field)),+];
                format!("{}({})", $python, fields.join(", "))
            }

            $($($extra)*)?
        }
    };
}

value_class! {
    /// The constants of a differential-drive robot; the defaults are the e-puck's as
    /// Webots models it: wheel radius 20.5 mm, axle (between the wheels' contact points)
    /// 52 mm, 1000 encoder steps per wheel turn, top wheel speed 6.28 rad/s (12.9 cm/s
    /// driving straight), round body 71 mm across. Metres and rad/s.
    PyRobot as "Robot", default PyRobot::from(Robot::EPUCK), {
        /// Wheel radius, metres.
        wheel_radius: f64,
        /// Distance between the wheels' contact points, metres.
        axle: f64,
        /// Encoder steps per wheel turn.
        encoder_steps: u32,
        /// Top wheel speed, rad/s.
        max_wheel_speed: f64,
        /// Diameter of the round body, metres.
        diameter: f64,
    }
    extra {
        /// Top speed driving straight, metres per second.
        #[getter]
        fn max_speed(&self) -> f64 {
            self.core().max_speed()
        }
    }
}

impl From<Robot> for PyRobot {
    fn from(robot: Robot) -> Self {
        PyRobot {
            wheel_radius: robot.wheel_radius,
            axle: robot.axle,
            encoder_steps: robot.encoder_steps,
            max_wheel_speed: robot.max_wheel_speed,
            diameter: robot.diameter,
        }
    }
}

impl PyRobot {
    /// The core's robot.
    pub fn core(&self) -> Robot {
        Robot {
            wheel_radius: self.wheel_radius,
            axle: self.axle,
            encoder_steps: self.encoder_steps,
            max_wheel_speed: self.max_wheel_speed,
            diameter: self.diameter,
        }
    }

    fn check(&self) -> PyResult<()> {
        Ok(self.core().validate()?)
    }
}

value_class! {
    /// The seeded error model; every value is a standard deviation. `slip` (√m): a
    /// wheel's contact point slips by `slip · √d` after rolling `d` metres; `wheel_radius`
    /// and `axle` (relative): the true radii and axle are drawn once per run;
    /// `camera_position` (metres) and `camera_heading_deg` (degrees): the overhead
    /// camera's fix. The defaults are the `medium` model (chosen, not measured);
    /// `Noise.preset(name)` gives `none`, `low`, `medium` or `high`.
    PyNoise as "Noise", default PyNoise::from(Noise::MEDIUM), {
        /// Slip, √m.
        slip: f64,
        /// Relative error of each wheel's radius.
        wheel_radius: f64,
        /// Relative error of the axle.
        axle: f64,
        /// Camera position error, metres.
        camera_position: f64,
        /// Camera heading error, degrees.
        camera_heading_deg: f64,
    }
    extra {
        /// The model called `name`: `none`, `low` (half of `medium`), `medium` or `high`
        /// (twice `medium`).
        #[staticmethod]
        fn preset(name: &str) -> PyResult<PyNoise> {
            Ok(PyNoise::from(Noise::preset(name)?))
        }
    }
}

impl From<Noise> for PyNoise {
    fn from(noise: Noise) -> Self {
        PyNoise {
            slip: noise.slip,
            wheel_radius: noise.wheel_radius,
            axle: noise.axle,
            camera_position: noise.camera_position,
            camera_heading_deg: noise.camera_heading.to_degrees(),
        }
    }
}

impl PyNoise {
    /// The core's error model.
    pub fn core(&self) -> Noise {
        Noise {
            slip: self.slip,
            wheel_radius: self.wheel_radius,
            axle: self.axle,
            camera_position: self.camera_position,
            camera_heading: self.camera_heading_deg.to_radians(),
        }
    }

    fn check(&self) -> PyResult<()> {
        Ok(self.core().validate()?)
    }
}

value_class! {
    /// The paper's controller: rotate in place to the next cell's heading, then drive to
    /// its centre. `replan_every`: moves between camera fixes and replans (the paper's
    /// N = 5; 0 never). Wheel speeds in rad/s, times in seconds, lengths in metres,
    /// angles in degrees. Apart from N, the defaults are chosen, not the paper's.
    PyController as "Controller", default PyController::from(Controller::default()), {
        /// Moves between two fixes and replans; 0 never replans.
        replan_every: usize,
        /// Wheel speed when driving, rad/s.
        drive_speed: f64,
        /// Wheel speed when rotating in place, rad/s.
        turn_speed: f64,
        /// Seconds per control step.
        control_period: f64,
        /// Heading error that starts a move with a rotation in place, degrees.
        turn_threshold_deg: f64,
        /// Heading error that ends a rotation, degrees.
        turn_tolerance_deg: f64,
        /// Distance ahead of the target that ends a move, metres.
        position_tolerance: f64,
        /// Sideways offset above which the robot turns to the target again, metres.
        lateral_tolerance: f64,
        /// Time constant of the steering, seconds.
        steer_time: f64,
        /// No steering in the last stretch of a move, metres.
        steer_distance: f64,
    }
}

impl From<Controller> for PyController {
    fn from(controller: Controller) -> Self {
        PyController {
            replan_every: controller.replan_every,
            drive_speed: controller.drive_speed,
            turn_speed: controller.turn_speed,
            control_period: controller.control_period,
            turn_threshold_deg: controller.turn_threshold.to_degrees(),
            turn_tolerance_deg: controller.turn_tolerance.to_degrees(),
            position_tolerance: controller.position_tolerance,
            lateral_tolerance: controller.lateral_tolerance,
            steer_time: controller.steer_time,
            steer_distance: controller.steer_distance,
        }
    }
}

impl PyController {
    /// The core's controller.
    pub fn core(&self) -> Controller {
        Controller {
            replan_every: self.replan_every,
            drive_speed: self.drive_speed,
            turn_speed: self.turn_speed,
            control_period: self.control_period,
            turn_threshold: self.turn_threshold_deg.to_radians(),
            turn_tolerance: self.turn_tolerance_deg.to_radians(),
            position_tolerance: self.position_tolerance,
            lateral_tolerance: self.lateral_tolerance,
            steer_time: self.steer_time,
            steer_distance: self.steer_distance,
        }
    }

    /// Its checks against the robot are made when a run starts.
    fn check(&self) -> PyResult<()> {
        Ok(())
    }
}
