//! `MovingObstacle`: a rectangle of cells moving along waypoints, as Python gives it to
//! a simulation and a run gives it back.

use crate::navigation::Mover;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A rectangle of `size` `(columns, rows)` cells whose top-left corner moves along
/// `waypoints` (`(x, y)` in cells, fractions allowed) at `speed` metres per second,
/// after standing `delay` seconds at the first; with `loop` it goes round again from
/// the last waypoint to the first, else it stops there. Checked when made; against
/// the map when a simulation starts.
#[pyclass(
    name = "MovingObstacle",
    module = "caplan._core",
    frozen,
    get_all,
    eq,
    from_py_object
)]
#[derive(Clone, Debug, PartialEq)]
pub struct PyMovingObstacle {
    size: (usize, usize),
    waypoints: Vec<(f64, f64)>,
    speed: f64,
    #[pyo3(name = "loop")]
    looping: bool,
    delay: f64,
}

impl From<Mover> for PyMovingObstacle {
    fn from(mover: Mover) -> Self {
        PyMovingObstacle {
            size: mover.size,
            waypoints: mover.waypoints,
            speed: mover.speed,
            looping: mover.looping,
            delay: mover.delay,
        }
    }
}

impl PyMovingObstacle {
    /// The core's mover.
    pub fn core(&self) -> Mover {
        Mover {
            size: self.size,
            waypoints: self.waypoints.clone(),
            speed: self.speed,
            looping: self.looping,
            delay: self.delay,
        }
    }
}

#[pymethods]
impl PyMovingObstacle {
    #[new]
    #[pyo3(signature = (size, waypoints, speed, r#loop = false, delay = 0.0))]
    fn new(
        size: (usize, usize),
        waypoints: Vec<(f64, f64)>,
        speed: f64,
        r#loop: bool,
        delay: f64,
    ) -> PyResult<Self> {
        let made = PyMovingObstacle {
            size,
            waypoints,
            speed,
            looping: r#loop,
            delay,
        };
        made.core().validate(1, None)?;
        Ok(made)
    }

    /// The fields as a plain dict (`size`, `waypoints`, `speed`, `loop`, `delay`), as
    /// obstacle files write them.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("size", [self.size.0, self.size.1])?;
        let waypoints: Vec<[f64; 2]> = self.waypoints.iter().map(|&(x, y)| [x, y]).collect();
        dict.set_item("waypoints", waypoints)?;
        dict.set_item("speed", self.speed)?;
        dict.set_item("loop", self.looping)?;
        dict.set_item("delay", self.delay)?;
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        format!(
            "MovingObstacle(size={:?}, waypoints={:?}, speed={:?}, loop={}, delay={:?})",
            self.size,
            self.waypoints,
            self.speed,
            if self.looping { "True" } else { "False" },
            self.delay
        )
    }
}
