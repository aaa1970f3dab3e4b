//! The record of a simulated run as frozen Python classes: `Run` with its arrays (one
//! row per control step), its `Summary`, and the `RoutePlan`s, `Fix`es and `Contact`s.

use super::super::convert::{array_2d, points_array};
use super::super::plan::PyMetrics;
use super::classes::{PyController, PyNoise, PyRobot};
use super::movers::PyMovingObstacle;
use crate::navigation::{Contact, Fix, Mover, PlanRecord, Run, Summary};
use numpy::ndarray::{Array1, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// Generates a frozen record class copied from a core struct of the same fields, with
/// `to_dict()` and a `repr`.
macro_rules! record_class {
    (
        $(#[$doc:meta])*
        $name:ident as $python:literal from $core:ty,
        { $($(#[$field_doc:meta])* $field:ident: $kind:ty),+ $(,)? }
    ) => {
        $(#[$doc])*
        #[pyclass(name = $python, module = "caplan._core", frozen, get_all)]
        #[derive(Clone, Debug, PartialEq)]
        pub struct $name {
            $($(#[$field_doc])* pub $field: $kind),+
        }

        impl From<&$core> for $name {
            fn from(core: &$core) -> Self {
                $name { $($field: core.$field.clone().into()),+ }
            }
        }

        #[pymethods]
        impl $name {
            /// The fields as a plain dict.
            pub fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
                let dict = PyDict::new(py);
                $(dict.set_item(stringify!($field), self.$field.clone())?;)+
                Ok(dict)
            }

            fn __repr__(&self) -> String {
                let fields: Vec<String> =
                    vec![$(format!("{}={:?}", stringify!($field), self.$field)),+];
                format!("{}({})", $python, fields.join(", "))
            }
        }
    };
}

record_class! {
    /// The measures of a run; seconds, metres and degrees. `travel_time` is
    /// `turning_time + driving_time`; `rotations` counts rotations in place executed and
    /// `turning_deg` the true heading change during them; `distance` is what the robot's
    /// centre drove; `deviation_*` its distance from the active planned route;
    /// `final_error` from the goal cell's centre at the end; `drift_*` and
    /// `heading_drift_*` between the odometry's estimate and the true pose; `contacts`
    /// touches of a wall or obstacle (`first_contact` the time of the first, `None`
    /// without one; `contact_time` the time spent touching); `mover_contacts` and
    /// `mover_contact_time` the same with moving obstacles, counted apart;
    /// `waiting_time` the time stood waiting for a route among them; `planned_length`
    /// the first route's polyline.
    PySummary as "Summary" from Summary, {
        travel_time: f64,
        turning_time: f64,
        driving_time: f64,
        rotations: usize,
        turning_deg: f64,
        distance: f64,
        moves: usize,
        plans: usize,
        deviation_mean: f64,
        deviation_max: f64,
        final_error: f64,
        drift_final: f64,
        drift_max: f64,
        heading_drift_final: f64,
        heading_drift_max: f64,
        contacts: usize,
        first_contact: Option<f64>,
        contact_time: f64,
        mover_contacts: usize,
        mover_contact_time: f64,
        waiting_time: f64,
        planned_length: f64,
    }
}

/// A pose `(x, y, θ)` as a tuple.
fn pose(pose: &crate::navigation::Pose) -> (f64, f64, f64) {
    (pose.x, pose.y, pose.theta)
}

/// A camera fix: at `time` seconds, the true pose and the measured one (which replaced
/// the odometry's estimate), and the measured pose's cell (it may lie off the map).
#[pyclass(name = "Fix", module = "caplan._core", frozen, get_all)]
#[derive(Clone, Debug, PartialEq)]
pub struct PyFix {
    time: f64,
    pose: (f64, f64, f64),
    measured: (f64, f64, f64),
    cell: (i64, i64),
}

/// The start of a contact: time, the robot's centre (metres), the solid cell touched
/// (a coordinate out of range for the outside of the map; a moving obstacle's top-left
/// cell) and `mover`, the index of the moving obstacle touched (`None` for the map's
/// walls and obstacles).
#[pyclass(name = "Contact", module = "caplan._core", frozen, get_all)]
#[derive(Clone, Debug, PartialEq)]
pub struct PyContact {
    time: f64,
    position: (f64, f64),
    cell: (i64, i64),
    mover: Option<usize>,
}

#[pymethods]
impl PyFix {
    /// The fields as a plain dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("time", self.time)?;
        dict.set_item("pose", self.pose)?;
        dict.set_item("measured", self.measured)?;
        dict.set_item("cell", self.cell)?;
        Ok(dict)
    }
}

#[pymethods]
impl PyContact {
    /// The fields as a plain dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("time", self.time)?;
        dict.set_item("position", self.position)?;
        dict.set_item("cell", self.cell)?;
        dict.set_item("mover", self.mover)?;
        Ok(dict)
    }
}

/// One plan of a run: at `time` seconds, after `moves` moves, from `cell`; `route` an
/// `(N, 2)` int32 array of `(x, y)` cells.
#[pyclass(name = "RoutePlan", module = "caplan._core", frozen, get_all)]
pub struct PyRoutePlan {
    time: f64,
    moves: usize,
    cell: (usize, usize),
    route: Py<PyArray2<i32>>,
    shading_dropped: bool,
}

#[pymethods]
impl PyRoutePlan {
    /// The fields as a plain dict, the route as a list of `[x, y]`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("time", self.time)?;
        dict.set_item("moves", self.moves)?;
        dict.set_item("cell", [self.cell.0, self.cell.1])?;
        dict.set_item("route", self.route.bind(py).call_method0("tolist")?)?;
        dict.set_item("shading_dropped", self.shading_dropped)?;
        Ok(dict)
    }
}

/// What a run was asked to do, kept with its record.
pub struct Setup {
    pub variant: &'static str,
    pub start: (usize, usize),
    pub goal: (usize, usize),
    pub cell_size: f64,
    pub robot: PyRobot,
    pub noise: PyNoise,
    pub controller: PyController,
}

/// One simulated run. `outcome` is `"reached"` (the route was driven to its end and
/// the robot stands in the goal cell), `"missed"` (it believes it is there but is not),
/// `"no route"`, `"blocked"` (no route left among moving obstacles for the waiting
/// time) or `"timeout"`. The arrays hold one row per control step and one at the
/// end: `times` (T,), `poses` (T, 3) the true `(x, y, θ)`, `odometry` (T, 3) the
/// estimate, `wheel_speeds` (T, 2) the commanded wheel speeds (rad/s) held until the
/// next row, `phases` (T,) uint8 (0 idle, 1 turn, 2 drive), `touching` (T,) whether the
/// disc touched a wall before the next row. Poses are in the map frame: metres along
/// the columns and the rows, origin at the map's top-left corner, θ from +x towards +y.
#[pyclass(name = "Run", module = "caplan._core", frozen, get_all)]
pub struct PyRun {
    outcome: &'static str,
    seed: u64,
    variant: &'static str,
    start: (usize, usize),
    goal: (usize, usize),
    cell_size: f64,
    summary: Py<PySummary>,
    planned: Option<Py<PyMetrics>>,
    times: Py<PyArray1<f64>>,
    poses: Py<PyArray2<f64>>,
    odometry: Py<PyArray2<f64>>,
    wheel_speeds: Py<PyArray2<f64>>,
    phases: Py<PyArray1<u8>>,
    touching: Py<PyArray1<bool>>,
    plans: Py<PyTuple>,
    fixes: Py<PyTuple>,
    contacts: Py<PyTuple>,
    wheels: Py<PyDict>,
    robot: PyRobot,
    noise: PyNoise,
    controller: PyController,
    /// The moving obstacles: those given, then the walkers.
    movers: Py<PyTuple>,
}

impl PyRun {
    /// The Python record of `run`.
    pub fn new(py: Python<'_>, run: Run, setup: &Setup) -> PyResult<PyRun> {
        let samples = &run.samples;
        let rows = samples.len();
        let flat = |values: &dyn Fn(&crate::navigation::Sample) -> Vec<f64>| -> Vec<f64> {
            samples.iter().flat_map(values).collect()
        };
        let plans: Vec<PyRoutePlan> = run.plans.iter().map(|plan| route_plan(py, plan)).collect();
        let fixes = run.fixes.iter().map(|fix: &Fix| PyFix {
            time: fix.time,
            pose: pose(&fix.pose),
            measured: pose(&fix.measured),
            cell: fix.cell,
        });
        let contacts = run.contacts.iter().map(|contact: &Contact| PyContact {
            time: contact.time,
            position: contact.position,
            cell: contact.cell,
            mover: contact.mover,
        });
        let wheels = PyDict::new(py);
        wheels.set_item("left_radius", run.wheels.left_radius)?;
        wheels.set_item("right_radius", run.wheels.right_radius)?;
        wheels.set_item("axle", run.wheels.axle)?;
        let tuple = |items: Vec<Bound<'_, PyAny>>| PyTuple::new(py, items).map(Bound::unbind);
        Ok(PyRun {
            outcome: run.outcome.name(),
            seed: run.seed,
            variant: setup.variant,
            start: setup.start,
            goal: setup.goal,
            cell_size: setup.cell_size,
            summary: Py::new(py, PySummary::from(&run.summary))?,
            planned: run
                .planned
                .map(|metrics| Py::new(py, PyMetrics::from(metrics)))
                .transpose()?,
            times: Array1::from(samples.iter().map(|s| s.time).collect::<Vec<_>>())
                .into_pyarray(py)
                .unbind(),
            poses: array_2d(
                py,
                3,
                rows,
                flat(&|s| vec![s.pose.x, s.pose.y, s.pose.theta]),
            )
            .unbind(),
            odometry: array_2d(
                py,
                3,
                rows,
                flat(&|s| vec![s.estimate.x, s.estimate.y, s.estimate.theta]),
            )
            .unbind(),
            wheel_speeds: array_2d(py, 2, rows, flat(&|s| s.wheels.to_vec())).unbind(),
            phases: Array1::from(samples.iter().map(|s| s.phase as u8).collect::<Vec<_>>())
                .into_pyarray(py)
                .unbind(),
            touching: Array1::from(samples.iter().map(|s| s.touching).collect::<Vec<_>>())
                .into_pyarray(py)
                .unbind(),
            plans: tuple(
                plans
                    .into_iter()
                    .map(|plan| Ok(Py::new(py, plan)?.into_bound(py).into_any()))
                    .collect::<PyResult<_>>()?,
            )?,
            fixes: tuple(
                fixes
                    .map(|fix| Ok(Py::new(py, fix)?.into_bound(py).into_any()))
                    .collect::<PyResult<_>>()?,
            )?,
            contacts: tuple(
                contacts
                    .map(|contact| Ok(Py::new(py, contact)?.into_bound(py).into_any()))
                    .collect::<PyResult<_>>()?,
            )?,
            wheels: wheels.unbind(),
            robot: setup.robot.clone(),
            noise: setup.noise.clone(),
            controller: setup.controller.clone(),
            movers: tuple(
                run.movers
                    .iter()
                    .map(|mover| {
                        let mover = PyMovingObstacle::from(mover.clone());
                        Ok(Py::new(py, mover)?.into_bound(py).into_any())
                    })
                    .collect::<PyResult<_>>()?,
            )?,
        })
    }
}

fn route_plan(py: Python<'_>, plan: &PlanRecord) -> PyRoutePlan {
    PyRoutePlan {
        time: plan.time,
        moves: plan.moves,
        cell: plan.cell,
        route: points_array(py, &plan.route).unbind(),
        shading_dropped: plan.shading_dropped,
    }
}

#[pymethods]
impl PyRun {
    /// Whether the robot reached the goal cell.
    #[getter]
    fn reached(&self) -> bool {
        self.outcome == "reached"
    }

    /// The first planned route, an (N, 2) int32 array of `(x, y)` cells, or `None`.
    #[getter]
    fn route(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        let plans = self.plans.bind(py);
        if plans.is_empty() {
            return Ok(None);
        }
        Ok(Some(plans.get_item(0)?.getattr("route")?.unbind()))
    }

    /// Where the moving obstacles stand at each of `times` (seconds): a float64
    /// `(len(times), movers, 4)` array of `left, top, right, bottom` in metres.
    fn movers_at<'py>(
        &self,
        py: Python<'py>,
        times: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let movers: Vec<Mover> = self
            .movers
            .bind(py)
            .iter()
            .map(|mover| Ok(mover.cast::<PyMovingObstacle>()?.get().core()))
            .collect::<PyResult<_>>()?;
        let flat: Vec<f64> = times
            .iter()
            .flat_map(|&time| {
                movers
                    .iter()
                    .flat_map(move |mover| mover.rectangle(time, self.cell_size))
            })
            .collect();
        Ok(Array3::from_shape_vec((times.len(), movers.len(), 4), flat)
            .expect("four values per mover and time")
            .into_pyarray(py))
    }

    /// The run as JSON-ready data; `trajectory` adds the per-step arrays as lists.
    #[pyo3(signature = (*, trajectory = false))]
    fn to_dict<'py>(&self, py: Python<'py>, trajectory: bool) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("outcome", self.outcome)?;
        dict.set_item("reached", self.reached())?;
        dict.set_item("seed", self.seed)?;
        dict.set_item("variant", self.variant)?;
        dict.set_item("start", [self.start.0, self.start.1])?;
        dict.set_item("goal", [self.goal.0, self.goal.1])?;
        dict.set_item("cell_size", self.cell_size)?;
        dict.set_item("summary", self.summary.get().to_dict(py)?)?;
        let planned = match &self.planned {
            Some(metrics) => Some(metrics.get().to_dict(py)?),
            None => None,
        };
        dict.set_item("planned", planned)?;
        dict.set_item("true_wheels", self.wheels.bind(py).copy()?)?;
        let listed = |items: &Py<PyTuple>| -> PyResult<Bound<'py, PyList>> {
            let list = PyList::empty(py);
            for item in items.bind(py).iter() {
                list.append(item.call_method0("to_dict")?)?;
            }
            Ok(list)
        };
        dict.set_item("plans", listed(&self.plans)?)?;
        dict.set_item("fixes", listed(&self.fixes)?)?;
        dict.set_item("contacts", listed(&self.contacts)?)?;
        dict.set_item("movers", listed(&self.movers)?)?;
        if trajectory {
            let steps = PyDict::new(py);
            for (name, array) in [
                ("times", self.times.bind(py).as_any()),
                ("poses", self.poses.bind(py).as_any()),
                ("odometry", self.odometry.bind(py).as_any()),
                ("wheel_speeds", self.wheel_speeds.bind(py).as_any()),
                ("phases", self.phases.bind(py).as_any()),
                ("touching", self.touching.bind(py).as_any()),
            ] {
                steps.set_item(name, array.call_method0("tolist")?)?;
            }
            dict.set_item("trajectory", steps)?;
        }
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        format!(
            "Run(outcome={:?}, seed={}, variant={:?}, start={:?}, goal={:?})",
            self.outcome, self.seed, self.variant, self.start, self.goal
        )
    }
}
