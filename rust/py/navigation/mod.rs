//! Bindings of navigation: the parameter classes, `SimulationOptions`, `simulate` (many
//! seeds in parallel), the `Navigator` a robot controller drives with, and
//! `solid_boxes`.
//!
//! Poses are `(x, y, θ)` in the map frame: metres along the columns and the rows,
//! origin at the map's top-left corner, θ from +x towards +y.

mod classes;
mod movers;
mod navigator;
mod run;

use super::convert::{endpoints, Cells, Keywords};
use super::detach::detach;
use super::options::PyPlanOptions;
use crate::error::Error;
use crate::navigation::{self, ContactMode, Noise, Options, Slip};
use classes::{PyController, PyNoise, PyRobot};
pub use movers::PyMovingObstacle;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use run::{PyRun, Setup};

/// Everything a run needs besides the map, its endpoints and the seed: the planner's
/// options `plan`, the `robot`, the `noise` model, the `controller`, the `contact` mode
/// (`"slide"` along a wall or `"stop"` against it), `max_time` (simulated seconds), a
/// `route` of `(x, y)` cells to drive instead of planning (nothing is replanned then),
/// the initial `heading_deg` (`None`: facing the first move), `slips`, disturbances
/// `(time, dx, dy, dtheta_deg)` injected while the encoders notice nothing,
/// `obstacles` (`MovingObstacle`s) and `people` (seeded walkers of a person's size),
/// which the camera shows the planner at every fix, and how a robot without a route
/// among them waits: a look every `wait_interval` seconds, blocked after
/// `blocked_timeout`.
#[pyclass(name = "SimulationOptions", module = "caplan._core", frozen)]
pub struct PySimulationOptions {
    options: Options,
    robot: PyRobot,
    noise: PyNoise,
    controller: PyController,
}

/// The keyword arguments of `SimulationOptions`.
const SIMULATION_KEYWORDS: [&str; 13] = [
    "plan",
    "robot",
    "noise",
    "controller",
    "contact",
    "max_time",
    "route",
    "heading_deg",
    "slips",
    "obstacles",
    "people",
    "wait_interval",
    "blocked_timeout",
];

#[pymethods]
impl PySimulationOptions {
    #[new]
    #[pyo3(signature = (**keywords))]
    fn new(keywords: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let keywords = Keywords::new(keywords, &SIMULATION_KEYWORDS, "SimulationOptions")?;
        let plan: Option<PyPlanOptions> = keywords.get("plan")?;
        let robot: Option<PyRobot> = keywords.get("robot")?;
        let noise: Option<PyNoise> = keywords.get("noise")?;
        let controller: Option<PyController> = keywords.get("controller")?;
        let contact: String = keywords.get("contact")?.unwrap_or_else(|| "slide".into());
        let max_time: f64 = keywords.get("max_time")?.unwrap_or(1800.0);
        let route: Option<Vec<(i128, i128)>> = keywords.get("route")?;
        let heading_deg: Option<f64> = keywords.get("heading_deg")?;
        let slips: Vec<(f64, f64, f64, f64)> = keywords.get("slips")?.unwrap_or_default();
        let obstacles: Vec<PyMovingObstacle> = keywords.get("obstacles")?.unwrap_or_default();
        let people: usize = keywords.get("people")?.unwrap_or(0);
        let default_wait = navigation::Waiting::default();
        let waiting = navigation::Waiting {
            interval: keywords
                .get("wait_interval")?
                .unwrap_or(default_wait.interval),
            timeout: keywords
                .get("blocked_timeout")?
                .unwrap_or(default_wait.timeout),
        };
        let robot = robot.unwrap_or_else(|| PyRobot::from(navigation::Robot::EPUCK));
        let noise = noise.unwrap_or_else(|| PyNoise::from(Noise::MEDIUM));
        let controller =
            controller.unwrap_or_else(|| PyController::from(navigation::Controller::default()));
        let route = route
            .map(|cells| {
                cells
                    .into_iter()
                    .map(|(x, y)| match (usize::try_from(x), usize::try_from(y)) {
                        (Ok(x), Ok(y)) => Ok((x, y)),
                        _ => Err(Error::Parameter(format!(
                            "the route's cell ({x}, {y}) is outside the map"
                        ))),
                    })
                    .collect::<Result<Vec<_>, _>>()
            })
            .transpose()?;
        let options = Options {
            plan: plan.map_or_else(Default::default, |plan| plan.inner),
            robot: robot.core(),
            noise: noise.core(),
            controller: controller.core(),
            contact: ContactMode::from_name(&contact)?,
            seed: 0,
            max_time,
            route,
            heading: heading_deg.map(f64::to_radians),
            slips: slips
                .into_iter()
                .map(|(time, dx, dy, dtheta_deg)| Slip {
                    time,
                    dx,
                    dy,
                    dtheta: dtheta_deg.to_radians(),
                })
                .collect(),
            movers: obstacles.iter().map(PyMovingObstacle::core).collect(),
            people,
            waiting,
        };
        options.plan.costs()?;
        Ok(PySimulationOptions {
            options,
            robot,
            noise,
            controller,
        })
    }

    /// The planner's options.
    #[getter]
    fn plan(&self) -> PyPlanOptions {
        PyPlanOptions {
            inner: self.options.plan,
        }
    }

    /// The robot.
    #[getter]
    fn robot(&self) -> PyRobot {
        self.robot.clone()
    }

    /// The error model.
    #[getter]
    fn noise(&self) -> PyNoise {
        self.noise.clone()
    }

    /// The controller.
    #[getter]
    fn controller(&self) -> PyController {
        self.controller.clone()
    }

    /// `"slide"` or `"stop"`.
    #[getter]
    fn contact(&self) -> &'static str {
        self.options.contact.name()
    }

    /// Simulated seconds after which a run gives up.
    #[getter]
    fn max_time(&self) -> f64 {
        self.options.max_time
    }
}

/// Simulates the robot driving from `start` to `goal` (both `(x, y)` cells) on `grid`
/// (uint8 `[y, x]`, 0 free, 1 wall, 2 obstacle) of `cell_size` metres a cell, once per
/// seed, in parallel with the GIL released. Returns one `Run` per seed, in order.
#[pyfunction]
#[pyo3(name = "simulate", signature = (grid, start, goal, options, *, cell_size, seeds))]
fn py_simulate(
    py: Python<'_>,
    grid: PyReadonlyArray2<'_, u8>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    options: &PySimulationOptions,
    cell_size: f64,
    seeds: Vec<u64>,
) -> PyResult<Vec<PyRun>> {
    let cells = Cells::of(&grid);
    let map = cells.grid(Some(cell_size))?;
    let (start, goal) = endpoints(&map, start, goal)?;
    let core = &options.options;
    let runs = detach(py, true, || {
        navigation::simulate_many(&map, start, goal, core, &seeds)
    })?;
    let setup = Setup {
        variant: core.plan.variant.name(),
        start,
        goal,
        cell_size,
        robot: options.robot.clone(),
        noise: options.noise.clone(),
        controller: options.controller.clone(),
    };
    runs.into_iter()
        .map(|run| PyRun::new(py, run, &setup))
        .collect()
}

/// The map's wall and obstacle cells as few boxes: an `(N, 5)` int32 array of
/// `x0, y0, x1, y1, code` (corners inclusive, code 1 wall or 2 obstacle).
#[pyfunction]
#[pyo3(name = "solid_boxes")]
fn py_solid_boxes<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
) -> PyResult<Bound<'py, PyArray2<i32>>> {
    let cells = Cells::of(&grid);
    let map = cells.grid(None)?;
    let boxes = py.detach(|| navigation::solid_boxes(&map));
    let flat: Vec<i32> = boxes
        .iter()
        .flat_map(|b| b.map(|value| value as i32))
        .collect();
    Ok(Array2::from_shape_vec((boxes.len(), 5), flat)
        .expect("five values per box")
        .into_pyarray(py))
}

/// The names of the error models, mildest first.
#[pyfunction]
fn noise_models() -> Vec<&'static str> {
    Noise::PRESETS.to_vec()
}

/// Adds the navigation classes and functions to `_core`.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<PyRobot>()?;
    module.add_class::<PyNoise>()?;
    module.add_class::<PyController>()?;
    module.add_class::<PySimulationOptions>()?;
    module.add_class::<run::PyRun>()?;
    module.add_class::<run::PySummary>()?;
    module.add_class::<run::PyRoutePlan>()?;
    module.add_class::<run::PyFix>()?;
    module.add_class::<run::PyContact>()?;
    module.add_class::<PyMovingObstacle>()?;
    module.add_class::<navigator::PyNavigator>()?;
    module.add_function(wrap_pyfunction!(py_simulate, module)?)?;
    module.add_function(wrap_pyfunction!(py_solid_boxes, module)?)?;
    module.add_function(wrap_pyfunction!(noise_models, module)?)?;
    module.add("MAX_PEOPLE", navigation::movers::MAX_PEOPLE)?;
    Ok(())
}
