//! Bindings of navigation: `simulate` (many seeds in parallel), the `Navigator` that a
//! robot controller drives with, `solid_boxes`, and the defaults of the robot, the
//! error model and the controller.
//!
//! Options come in as dicts of plain numbers in the core's units (metres, seconds,
//! radians); runs go out as dicts of new arrays. Poses are `(x, y, θ)` in the map frame:
//! metres along the columns and the rows, origin at the map's top-left corner, θ from
//! +x towards +y.

use super::convert::{array_2d, grid_cells, point, points_array};
use super::PyMetrics;
use crate::navigation::{
    self, Action, ContactMode, Controller, Navigator, Noise, Options, Pose, Robot, Run, Slip,
};
use crate::planner::{PlanOptions, Variant};
use numpy::ndarray::{Array1, Array2};
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// A number of an options dict; a missing key is a `TypeError`.
fn number(options: &Bound<'_, PyDict>, what: &str, key: &str) -> PyResult<f64> {
    match options.get_item(key)? {
        Some(value) => value.extract::<f64>().map_err(|_| {
            PyTypeError::new_err(format!(
                "{what} option {key:?} must be a number, not {value}"
            ))
        }),
        None => Err(PyTypeError::new_err(format!("{what} options lack {key:?}"))),
    }
}

fn robot_of(options: &Bound<'_, PyDict>) -> PyResult<Robot> {
    let steps = number(options, "robot", "encoder_steps")?;
    if !(steps.fract() == 0.0 && (1.0..=f64::from(u32::MAX)).contains(&steps)) {
        return Err(PyTypeError::new_err(format!(
            "robot option \"encoder_steps\" must be a positive whole number, not {steps}"
        )));
    }
    Ok(Robot {
        wheel_radius: number(options, "robot", "wheel_radius")?,
        axle: number(options, "robot", "axle")?,
        encoder_steps: steps as u32,
        max_wheel_speed: number(options, "robot", "max_wheel_speed")?,
        diameter: number(options, "robot", "diameter")?,
    })
}

fn noise_of(options: &Bound<'_, PyDict>) -> PyResult<Noise> {
    Ok(Noise {
        slip: number(options, "noise", "slip")?,
        wheel_radius: number(options, "noise", "wheel_radius")?,
        axle: number(options, "noise", "axle")?,
        camera_position: number(options, "noise", "camera_position")?,
        camera_heading: number(options, "noise", "camera_heading")?,
    })
}

fn controller_of(options: &Bound<'_, PyDict>) -> PyResult<Controller> {
    let every = number(options, "controller", "replan_every")?;
    if !(every.fract() == 0.0 && (0.0..1e9).contains(&every)) {
        return Err(PyTypeError::new_err(format!(
            "controller option \"replan_every\" must be a whole number, at least 0, not {every}"
        )));
    }
    Ok(Controller {
        replan_every: every as usize,
        drive_speed: number(options, "controller", "drive_speed")?,
        turn_speed: number(options, "controller", "turn_speed")?,
        control_period: number(options, "controller", "control_period")?,
        turn_threshold: number(options, "controller", "turn_threshold")?,
        turn_tolerance: number(options, "controller", "turn_tolerance")?,
        position_tolerance: number(options, "controller", "position_tolerance")?,
        lateral_tolerance: number(options, "controller", "lateral_tolerance")?,
        steer_time: number(options, "controller", "steer_time")?,
        steer_distance: number(options, "controller", "steer_distance")?,
    })
}

fn robot_dict<'py>(py: Python<'py>, robot: &Robot) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("wheel_radius", robot.wheel_radius)?;
    dict.set_item("axle", robot.axle)?;
    dict.set_item("encoder_steps", robot.encoder_steps)?;
    dict.set_item("max_wheel_speed", robot.max_wheel_speed)?;
    dict.set_item("diameter", robot.diameter)?;
    Ok(dict)
}

fn noise_dict<'py>(py: Python<'py>, noise: &Noise) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("slip", noise.slip)?;
    dict.set_item("wheel_radius", noise.wheel_radius)?;
    dict.set_item("axle", noise.axle)?;
    dict.set_item("camera_position", noise.camera_position)?;
    dict.set_item("camera_heading", noise.camera_heading)?;
    Ok(dict)
}

fn controller_dict<'py>(py: Python<'py>, controller: &Controller) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("replan_every", controller.replan_every)?;
    dict.set_item("drive_speed", controller.drive_speed)?;
    dict.set_item("turn_speed", controller.turn_speed)?;
    dict.set_item("control_period", controller.control_period)?;
    dict.set_item("turn_threshold", controller.turn_threshold)?;
    dict.set_item("turn_tolerance", controller.turn_tolerance)?;
    dict.set_item("position_tolerance", controller.position_tolerance)?;
    dict.set_item("lateral_tolerance", controller.lateral_tolerance)?;
    dict.set_item("steer_time", controller.steer_time)?;
    dict.set_item("steer_distance", controller.steer_distance)?;
    Ok(dict)
}

/// The defaults of the core: `robot` (the e-puck), `noise` (each preset by name) and
/// `controller`, as dicts in the core's units.
#[pyfunction]
#[pyo3(name = "navigation_defaults")]
fn py_navigation_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("robot", robot_dict(py, &Robot::EPUCK)?)?;
    let presets = PyDict::new(py);
    for name in Noise::PRESETS {
        presets.set_item(name, noise_dict(py, &Noise::preset(name)?)?)?;
    }
    dict.set_item("noise", presets)?;
    dict.set_item("controller", controller_dict(py, &Controller::default())?)?;
    dict.set_item("max_time", Options::default().max_time)?;
    Ok(dict)
}

/// Every simulation option but the seed, read from the Python arguments.
#[allow(clippy::too_many_arguments)]
fn options_of(
    variant: &str,
    inflate: usize,
    kl: Option<f64>,
    kd: Option<f64>,
    corner_cutting: bool,
    literal: bool,
    cell_size: f64,
    robot: &Bound<'_, PyDict>,
    noise: Option<&Bound<'_, PyDict>>,
    controller: &Bound<'_, PyDict>,
    contact: &str,
    max_time: f64,
    route: Option<Vec<(i64, i64)>>,
    heading: Option<f64>,
    slips: Vec<(f64, f64, f64, f64)>,
    width: usize,
    height: usize,
) -> PyResult<Options> {
    let route = match route {
        Some(cells) => Some(
            cells
                .into_iter()
                .map(|cell| point("route", cell, width, height))
                .collect::<Result<Vec<_>, _>>()?,
        ),
        None => None,
    };
    Ok(Options {
        variant: Variant::from_name(variant)?,
        plan: PlanOptions {
            inflate,
            lateral_cost: kl,
            diagonal_cost: kd,
            corner_cutting,
            literal,
            cell_size,
            stop_at_start: false,
        },
        robot: robot_of(robot)?,
        noise: match noise {
            Some(noise) => noise_of(noise)?,
            None => Noise::NONE,
        },
        controller: controller_of(controller)?,
        contact: ContactMode::from_name(contact)?,
        seed: 0,
        max_time,
        route,
        heading,
        slips: slips
            .into_iter()
            .map(|(time, dx, dy, dtheta)| Slip {
                time,
                dx,
                dy,
                dtheta,
            })
            .collect(),
    })
}

fn run_dict<'py>(py: Python<'py>, run: Run) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("outcome", run.outcome.name())?;
    dict.set_item("reached", run.outcome == navigation::Outcome::Reached)?;
    dict.set_item("seed", run.seed)?;

    let s = &run.summary;
    let summary = PyDict::new(py);
    summary.set_item("travel_time", s.travel_time)?;
    summary.set_item("turning_time", s.turning_time)?;
    summary.set_item("driving_time", s.driving_time)?;
    summary.set_item("rotations", s.rotations)?;
    summary.set_item("turning_deg", s.turning_deg)?;
    summary.set_item("distance", s.distance)?;
    summary.set_item("moves", s.moves)?;
    summary.set_item("plans", s.plans)?;
    summary.set_item("deviation_mean", s.deviation_mean)?;
    summary.set_item("deviation_max", s.deviation_max)?;
    summary.set_item("final_error", s.final_error)?;
    summary.set_item("drift_final", s.drift_final)?;
    summary.set_item("drift_max", s.drift_max)?;
    summary.set_item("heading_drift_final", s.heading_drift_final)?;
    summary.set_item("heading_drift_max", s.heading_drift_max)?;
    summary.set_item("contacts", s.contacts)?;
    summary.set_item("first_contact", s.first_contact)?;
    summary.set_item("contact_time", s.contact_time)?;
    summary.set_item("planned_length", s.planned_length)?;
    dict.set_item("summary", summary)?;
    dict.set_item(
        "planned",
        match &run.planned {
            Some(metrics) => Some(PyMetrics::from(*metrics).to_dict(py)?),
            None => None,
        },
    )?;

    let samples = &run.samples;
    let times: Vec<f64> = samples.iter().map(|sample| sample.time).collect();
    let poses: Vec<f64> = samples
        .iter()
        .flat_map(|sample| [sample.pose.x, sample.pose.y, sample.pose.theta])
        .collect();
    let odometry: Vec<f64> = samples
        .iter()
        .flat_map(|sample| [sample.estimate.x, sample.estimate.y, sample.estimate.theta])
        .collect();
    let wheels: Vec<f64> = samples.iter().flat_map(|sample| sample.wheels).collect();
    let phases: Vec<u8> = samples.iter().map(|sample| sample.phase as u8).collect();
    let touching: Vec<bool> = samples.iter().map(|sample| sample.touching).collect();
    dict.set_item("times", Array1::from(times).into_pyarray(py))?;
    dict.set_item("poses", array_2d(py, 3, samples.len(), poses))?;
    dict.set_item("odometry", array_2d(py, 3, samples.len(), odometry))?;
    dict.set_item("wheel_speeds", array_2d(py, 2, samples.len(), wheels))?;
    dict.set_item("phases", Array1::from(phases).into_pyarray(py))?;
    dict.set_item("touching", Array1::from(touching).into_pyarray(py))?;

    let plans = PyList::empty(py);
    for record in &run.plans {
        let plan = PyDict::new(py);
        plan.set_item("time", record.time)?;
        plan.set_item("moves", record.moves)?;
        plan.set_item("cell", record.cell)?;
        plan.set_item("route", points_array(py, &record.route))?;
        plan.set_item("shading_dropped", record.shading_dropped)?;
        plans.append(plan)?;
    }
    dict.set_item("plans", plans)?;

    let fixes = PyList::empty(py);
    for fix in &run.fixes {
        let entry = PyDict::new(py);
        entry.set_item("time", fix.time)?;
        entry.set_item("pose", (fix.pose.x, fix.pose.y, fix.pose.theta))?;
        entry.set_item(
            "measured",
            (fix.measured.x, fix.measured.y, fix.measured.theta),
        )?;
        entry.set_item("cell", fix.cell)?;
        fixes.append(entry)?;
    }
    dict.set_item("fixes", fixes)?;

    let contacts = PyList::empty(py);
    for contact in &run.contacts {
        let entry = PyDict::new(py);
        entry.set_item("time", contact.time)?;
        entry.set_item("position", contact.position)?;
        entry.set_item("cell", contact.cell)?;
        contacts.append(entry)?;
    }
    dict.set_item("contacts", contacts)?;

    let true_wheels = PyDict::new(py);
    true_wheels.set_item("left_radius", run.wheels.left_radius)?;
    true_wheels.set_item("right_radius", run.wheels.right_radius)?;
    true_wheels.set_item("axle", run.wheels.axle)?;
    dict.set_item("wheels", true_wheels)?;
    Ok(dict)
}

/// Simulates the robot driving from `start` to `goal` (both `(x, y)` cells) on `grid`
/// (C-contiguous uint8 `[y, x]`, 0 free, 1 wall, 2 obstacle), once per seed, in
/// parallel with the GIL released. Returns one dict per seed, in order.
#[pyfunction]
#[pyo3(
    name = "simulate",
    signature = (
        grid, start, goal, variant, *, inflate, kl, kd, corner_cutting, literal, cell_size,
        robot, noise, controller, contact, seeds, max_time, route, heading, slips
    )
)]
#[allow(clippy::too_many_arguments)]
fn py_simulate<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
    start: (i64, i64),
    goal: (i64, i64),
    variant: &str,
    inflate: usize,
    kl: Option<f64>,
    kd: Option<f64>,
    corner_cutting: bool,
    literal: bool,
    cell_size: f64,
    robot: &Bound<'py, PyDict>,
    noise: &Bound<'py, PyDict>,
    controller: &Bound<'py, PyDict>,
    contact: &str,
    seeds: Vec<u64>,
    max_time: f64,
    route: Option<Vec<(i64, i64)>>,
    heading: Option<f64>,
    slips: Vec<(f64, f64, f64, f64)>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let (width, height, cells) = grid_cells(&grid);
    let start = point("start", start, width, height)?;
    let goal = point("goal", goal, width, height)?;
    let options = options_of(
        variant,
        inflate,
        kl,
        kd,
        corner_cutting,
        literal,
        cell_size,
        robot,
        Some(noise),
        controller,
        contact,
        max_time,
        route,
        heading,
        slips,
        width,
        height,
    )?;
    let cells: &[u8] = &cells;
    let runs = py.detach(|| {
        navigation::simulate_many(width, height, cells, start, goal, &options, &seeds)
    })?;
    runs.into_iter().map(|run| run_dict(py, run)).collect()
}

/// The map's wall and obstacle cells as few boxes: an `(N, 5)` int32 array of
/// `x0, y0, x1, y1, code` (corners inclusive, code 1 wall or 2 obstacle).
#[pyfunction]
#[pyo3(name = "solid_boxes")]
fn py_solid_boxes<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
) -> PyResult<Bound<'py, PyArray2<i32>>> {
    let (width, height, cells) = grid_cells(&grid);
    let cells: &[u8] = &cells;
    let boxes = py.detach(|| navigation::solid_boxes(width, height, cells));
    let flat: Vec<i32> = boxes
        .iter()
        .flat_map(|b| b.map(|value| value as i32))
        .collect();
    Ok(Array2::from_shape_vec((boxes.len(), 5), flat)
        .expect("five values per box")
        .into_pyarray(py))
}

/// The robot's side of navigation, for a controller that drives a real or simulated
/// robot: feed it the encoder readings each control period, ask it for the next action
/// (`"wheels"`: set `wheels` for one period; `"fix"`: locate the robot and call `fix`;
/// `"done"`: see `finish`). Poses are `(x, y, θ)` in the map frame (metres, origin at
/// the map's top-left corner, y along the rows, θ from +x towards +y).
#[pyclass(name = "Navigator", module = "caplan._core")]
struct PyNavigator {
    inner: Navigator,
    wheels: (f64, f64),
    phase: u8,
}

#[pymethods]
impl PyNavigator {
    #[new]
    #[pyo3(signature = (
        grid, start, goal, variant, *, inflate, kl, kd, corner_cutting, literal, cell_size,
        robot, controller, route, heading
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        grid: PyReadonlyArray2<'_, u8>,
        start: (i64, i64),
        goal: (i64, i64),
        variant: &str,
        inflate: usize,
        kl: Option<f64>,
        kd: Option<f64>,
        corner_cutting: bool,
        literal: bool,
        cell_size: f64,
        robot: &Bound<'_, PyDict>,
        controller: &Bound<'_, PyDict>,
        route: Option<Vec<(i64, i64)>>,
        heading: Option<f64>,
    ) -> PyResult<PyNavigator> {
        let (width, height, cells) = grid_cells(&grid);
        let start = point("start", start, width, height)?;
        let goal = point("goal", goal, width, height)?;
        let options = options_of(
            variant,
            inflate,
            kl,
            kd,
            corner_cutting,
            literal,
            cell_size,
            robot,
            None,
            controller,
            "slide",
            1.0,
            route,
            heading,
            Vec::new(),
            width,
            height,
        )?;
        let inner = Navigator::new(width, height, &cells, start, goal, &options)?;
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
        match self.inner.next_action() {
            Action::Wheels(command) => {
                self.wheels = (command.left, command.right);
                self.phase = command.phase as u8;
                "wheels"
            }
            Action::Fix => {
                self.wheels = (0.0, 0.0);
                self.phase = 0;
                "fix"
            }
            Action::Done(_) => {
                self.wheels = (0.0, 0.0);
                self.phase = 0;
                "done"
            }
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

/// Adds the navigation functions to `_core`.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<PyNavigator>()?;
    module.add_function(wrap_pyfunction!(py_simulate, module)?)?;
    module.add_function(wrap_pyfunction!(py_solid_boxes, module)?)?;
    module.add_function(wrap_pyfunction!(py_navigation_defaults, module)?)?;
    Ok(())
}
