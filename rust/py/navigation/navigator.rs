//! The robot's side of navigation as a Python class, for a controller that drives a
//! real or simulated robot.

use super::super::convert::{endpoints, points_array, Cells};
use super::PySimulationOptions;
use crate::navigation::{Action, Navigator, Pose};
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

/// The robot's side of navigation: feed it the encoder readings each control period,
/// ask it for the next action (`"wheels"`: set `wheels` for one period; `"fix"`: locate
/// the robot and call `fix`; `"done"`: see `finish`). Poses are `(x, y, θ)` in the map
/// frame (metres, origin at the map's top-left corner, y along the rows, θ from +x
/// towards +y). Of `options` it uses the planner's options, the robot, the controller,
/// the route and the heading.
#[pyclass(name = "Navigator", module = "caplan._core")]
pub struct PyNavigator {
    inner: Navigator,
    wheels: (f64, f64),
    phase: u8,
}

#[pymethods]
impl PyNavigator {
    #[new]
    #[pyo3(signature = (grid, start, goal, options, *, cell_size))]
    fn new(
        grid: PyReadonlyArray2<'_, u8>,
        start: &Bound<'_, PyAny>,
        goal: &Bound<'_, PyAny>,
        options: &PySimulationOptions,
        cell_size: f64,
    ) -> PyResult<PyNavigator> {
        let cells = Cells::of(&grid);
        let map = cells.grid(Some(cell_size))?;
        let (start, goal) = endpoints(&map, start, goal)?;
        let inner = Navigator::new(&map, start, goal, &options.options)?;
        Ok(PyNavigator {
            inner,
            wheels: (0.0, 0.0),
            phase: 0,
        })
    }

    /// The encoders' absolute readings, radians (the first call only sets them).
    fn encoders(&mut self, left: f64, right: f64) {
        self.inner.encoders([left, right]);
    }

    /// The next action: `"wheels"`, `"fix"` or `"done"`.
    fn next_action(&mut self) -> &'static str {
        let action = self.inner.next_action();
        (self.wheels, self.phase) = match action {
            Action::Wheels(command) => ((command.left, command.right), command.phase as u8),
            Action::Fix | Action::Done(_) => ((0.0, 0.0), 0),
        };
        match action {
            Action::Wheels(_) => "wheels",
            Action::Fix => "fix",
            Action::Done(_) => "done",
        }
    }

    /// The located pose `(x, y, θ)` at `time` seconds: it becomes the estimate and the
    /// route is planned again from its cell.
    fn fix(&mut self, x: f64, y: f64, theta: f64, time: f64) -> PyResult<()> {
        Ok(self.inner.fix(Pose { x, y, theta }, time)?)
    }

    /// Replaces the estimate without replanning.
    fn locate(&mut self, x: f64, y: f64, theta: f64) {
        self.inner.locate(Pose { x, y, theta });
    }

    /// Wheel speeds `(left, right)` of the last `"wheels"` action, rad/s.
    #[getter]
    fn wheels(&self) -> (f64, f64) {
        self.wheels
    }

    /// What the last action does: 0 idle, 1 rotating in place, 2 driving.
    #[getter]
    fn phase(&self) -> u8 {
        self.phase
    }

    /// The odometry's estimate `(x, y, θ)`.
    #[getter]
    fn estimate(&self) -> (f64, f64, f64) {
        let pose = self.inner.estimate();
        (pose.x, pose.y, pose.theta)
    }

    /// The active route, an `(N, 2)` int32 array of `(x, y)` cells.
    #[getter]
    fn route<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i32>> {
        points_array(py, self.inner.route())
    }

    /// Moves completed.
    #[getter]
    fn moves(&self) -> usize {
        self.inner.moves()
    }

    /// Plans made, the first one included.
    #[getter]
    fn plans(&self) -> usize {
        self.inner.plans().len()
    }

    /// Rotations in place begun.
    #[getter]
    fn rotations(&self) -> usize {
        self.inner.rotations()
    }

    /// Why navigation ended (`"route end"`, `"at goal"`, `"no route"`, `"stuck"`), or
    /// `None` while it goes on.
    #[getter]
    fn finish(&self) -> Option<&'static str> {
        self.inner.finish().map(|finish| finish.name())
    }
}
