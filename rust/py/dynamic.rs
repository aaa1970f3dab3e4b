//! Bindings of dynamic maps: `Planner` (the lattice and goal distance kept as cells
//! change) and `DStarLite`, with the `RouteResult` of a route alone. They work with the
//! GIL released.

use super::convert::{array_2d, point, point_within, points_array, Cells};
use super::options::PyPlanOptions;
use super::plan::{plan_result_with_codes, PyMetrics, PyPlanResult};
use crate::dstar::DStarLite;
use crate::dynamic::update::{PhaseUpdate, Update};
use crate::dynamic::{outside, Planner};
use crate::error::{Endpoint, Error};
use crate::lattice::Point;
use crate::metrics::Metrics;
use crate::route::Route;
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A route alone, without the field and the lattice: `route` an `(N, 2)` int32 array
/// of `(x, y)` (or `None`), its `metrics`, `shading_dropped`.
#[pyclass(name = "RouteResult", module = "caplan._core", frozen, get_all)]
pub struct PyRouteResult {
    /// `(x, y)` of the start.
    start: (usize, usize),
    /// `(N, 2)` int32 array of `(x, y)`, start first; `None` without a route.
    route: Option<Py<PyArray2<i32>>>,
    /// Metrics of the route; `None` without a route.
    metrics: Option<Py<PyMetrics>>,
    /// The shading cut the goal off and was dropped (docs/model.md §3).
    shading_dropped: bool,
}

#[pymethods]
impl PyRouteResult {
    /// Whether a route was found.
    #[getter]
    fn found(&self) -> bool {
        self.route.is_some()
    }

    /// The fields as a dict, the route as a list of `[x, y]`, the metrics a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("start", [self.start.0, self.start.1])?;
        dict.set_item("found", self.found())?;
        let route = match &self.route {
            Some(route) => Some(route.bind(py).call_method0("tolist")?),
            None => None,
        };
        dict.set_item("route", route)?;
        let metrics = match &self.metrics {
            Some(metrics) => Some(metrics.get().to_dict(py)?),
            None => None,
        };
        dict.set_item("metrics", metrics)?;
        dict.set_item("shading_dropped", self.shading_dropped)?;
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        match &self.metrics {
            Some(metrics) => format!(
                "RouteResult(start={:?}, cost={:?}, moves={})",
                self.start,
                metrics.get().cost,
                metrics.get().moves
            ),
            None => format!("RouteResult(start={:?}, no route)", self.start),
        }
    }
}

/// The Python result of a route.
fn route_result(
    py: Python<'_>,
    start: Point,
    (route, metrics, shading_dropped): (Option<Route>, Option<Metrics>, bool),
) -> PyResult<PyRouteResult> {
    Ok(PyRouteResult {
        start,
        route: route.map(|route| points_array(py, &route.cells).unbind()),
        metrics: metrics
            .map(|metrics| Py::new(py, PyMetrics::from(metrics)))
            .transpose()?,
        shading_dropped,
    })
}

/// Cells `(x, y)` of an int64 `(N, 2)` array, each inside a map of `shape`.
fn cells_of(cells: &PyReadonlyArray2<'_, i64>, shape: (usize, usize)) -> PyResult<Vec<Point>> {
    let view = cells.as_array();
    let inside = |value: i64, size: usize| usize::try_from(value).ok().filter(|&v| v < size);
    view.rows()
        .into_iter()
        .map(
            |row| match (inside(row[0], shape.0), inside(row[1], shape.1)) {
                (Some(x), Some(y)) => Ok((x, y)),
                _ => Err(outside(i128::from(row[0]), i128::from(row[1]), shape).into()),
            },
        )
        .collect()
}

/// A cell value from a Python int: 0, 1 or 2 (else the first cell's
/// [`Error::BadCellValue`]).
fn cell_value(value: i64, cells: &[Point]) -> Result<u8, Error> {
    match u8::try_from(value) {
        Ok(code @ 0..=2) => Ok(code),
        _ => {
            let (x, y) = cells.first().copied().unwrap_or_default();
            Err(Error::BadCellValue { x, y, value })
        }
    }
}

/// A phase of an update as a dict: `method`, `cells`, `seconds`.
fn phase_dict<'py>(py: Python<'py>, phase: &PhaseUpdate) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("method", phase.method.name())?;
    dict.set_item("cells", phase.cells)?;
    dict.set_item("seconds", phase.seconds)?;
    Ok(dict)
}

/// An update as a dict.
fn update_dict<'py>(py: Python<'py>, update: &Update) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("change", update.change.name())?;
    dict.set_item("cells_changed", update.cells_changed)?;
    dict.set_item("enlarge", phase_dict(py, &update.enlarge)?)?;
    dict.set_item("shade", phase_dict(py, &update.shade)?)?;
    let diffuse = phase_dict(py, &update.diffuse)?;
    diffuse.set_item("raised", update.raised)?;
    diffuse.set_item("lowered", update.lowered)?;
    dict.set_item("diffuse", diffuse)?;
    dict.set_item("seconds", update.seconds)?;
    let plan = PyDict::new(py);
    plan.set_item("source", update.plan.source.name())?;
    plan.set_item("reason", update.plan.reason)?;
    plan.set_item("seconds", update.plan.seconds)?;
    dict.set_item("plan", plan)?;
    Ok(dict)
}

/// A planner for one goal on a map that changes (docs/model.md §1–§5): the lattice of
/// phases 1 and 2 and the goal distance are kept, and repaired locally by `set_cells`
/// and `update`; `plan(start)` equals `plan(grid, start, goal, options)` on the current
/// map. Made by `caplan.Planner`.
#[pyclass(name = "Planner", module = "caplan._core", subclass)]
pub struct PyPlanner {
    inner: Planner,
}

#[pymethods]
impl PyPlanner {
    #[new]
    #[pyo3(signature = (grid, goal, options, cell_size = None))]
    fn new(
        py: Python<'_>,
        grid: PyReadonlyArray2<'_, u8>,
        goal: &Bound<'_, PyAny>,
        options: &PyPlanOptions,
        cell_size: Option<f64>,
    ) -> PyResult<Self> {
        let cells = Cells::of(&grid);
        let map = cells.grid(cell_size)?;
        let goal = point(Endpoint::Goal, goal, &map)?;
        let options = options.inner;
        let inner = py.detach(|| Planner::new(&map, goal, &options))?;
        Ok(PyPlanner { inner })
    }

    /// The plan from `start`, a `PlanResult` as `caplan.plan` returns it.
    fn plan(&mut self, py: Python<'_>, start: &Bound<'_, PyAny>) -> PyResult<PyPlanResult> {
        let start = self.start(start)?;
        let inner = &mut self.inner;
        let (result, codes) = py.detach(|| {
            let result = inner.plan(start)?;
            let codes = inner.plan_codes(&result);
            Ok::<_, Error>((result, codes))
        })?;
        plan_result_with_codes(py, (start, self.inner.goal()), result, codes)
    }

    /// The route from `start` and its metrics, without copying the field and lattice.
    fn route(&mut self, py: Python<'_>, start: &Bound<'_, PyAny>) -> PyResult<PyRouteResult> {
        let start = self.start(start)?;
        let inner = &mut self.inner;
        let found = py.detach(|| inner.route(start))?;
        route_result(
            py,
            start,
            (found.route, found.metrics, found.shading_dropped),
        )
    }

    /// Sets the cells of an int64 `(N, 2)` array of `(x, y)` to `value`.
    fn set_cells(
        &mut self,
        py: Python<'_>,
        cells: PyReadonlyArray2<'_, i64>,
        value: i64,
    ) -> PyResult<()> {
        let cells = cells_of(&cells, self.inner.shape())?;
        let value = cell_value(value, &cells)?;
        let inner = &mut self.inner;
        py.detach(|| inner.set_cells(&cells, value).map(|_| ()))?;
        Ok(())
    }

    /// Replaces the map by `grid` (the same shape); only the differences are applied.
    fn update(&mut self, py: Python<'_>, grid: PyReadonlyArray2<'_, u8>) -> PyResult<()> {
        let cells = Cells::of(&grid);
        let (width, height) = self.inner.shape();
        if cells.shape() != (width, height) {
            return Err(Error::ShapeMismatch {
                width,
                height,
                cells: cells.shape().0 * cells.shape().1,
            }
            .into());
        }
        let map = cells.grid(None)?;
        let inner = &mut self.inner;
        py.detach(|| inner.update(map.cells()).map(|_| ()))?;
        Ok(())
    }

    /// The goal `(x, y)`; setting it repairs the lattice and diffuses a new field.
    #[getter]
    fn get_goal(&self) -> (usize, usize) {
        self.inner.goal()
    }

    #[setter]
    fn set_goal(&mut self, py: Python<'_>, goal: &Bound<'_, PyAny>) -> PyResult<()> {
        let goal = self.endpoint(Endpoint::Goal, goal)?;
        let inner = &mut self.inner;
        py.detach(|| inner.set_goal(goal).map(|_| ()))?;
        Ok(())
    }

    /// The plan options.
    #[getter]
    fn options(&self) -> PyPlanOptions {
        PyPlanOptions {
            inner: *self.inner.options(),
        }
    }

    /// A copy of the current map, uint8 `[y, x]`.
    #[getter]
    fn grid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u8>> {
        let (width, height) = self.inner.shape();
        array_2d(py, width, height, self.inner.cells().to_vec())
    }

    /// A copy of the lattice after phases 1 and 2 (with the goal, no start), uint8
    /// `[y, x]` codes of docs/model.md §1.
    #[getter]
    fn lattice<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u8>> {
        let (width, height) = self.inner.shape();
        array_2d(py, width, height, self.inner.codes().to_vec())
    }

    /// A copy of the goal distance of the lattice without a start, float64 `[y, x]`.
    #[getter]
    fn goal_distance<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (width, height) = self.inner.shape();
        let inner = &mut self.inner;
        let field = py.detach(|| inner.goal_distance())?;
        Ok(array_2d(py, width, height, field.into_values()))
    }

    /// What the last change did, phase by phase, and how the last plan was made.
    #[getter]
    fn last_update<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        update_dict(py, self.inner.last_update())
    }

    /// Bytes of the map, lattice and field the planner keeps.
    #[getter]
    fn nbytes(&self) -> usize {
        self.inner.bytes()
    }
}

impl PyPlanner {
    fn endpoint(&self, endpoint: Endpoint, value: &Bound<'_, PyAny>) -> PyResult<Point> {
        point_within(endpoint, value, self.inner.shape())
    }

    fn start(&self, value: &Bound<'_, PyAny>) -> PyResult<Point> {
        self.endpoint(Endpoint::Start, value)
    }
}

/// D* Lite (Koenig and Likhachev, 2002) on the planner's lattice, costs and corner
/// rule, searching from the goal and repairing its search as cells change and the
/// robot moves: the baseline of `Planner`. Made by `caplan.DStarLite`.
#[pyclass(name = "DStarLite", module = "caplan._core", subclass)]
pub struct PyDStarLite {
    inner: DStarLite,
    expanded: usize,
    seconds: (f64, f64),
}

#[pymethods]
impl PyDStarLite {
    #[new]
    #[pyo3(signature = (grid, goal, options, cell_size = None))]
    fn new(
        py: Python<'_>,
        grid: PyReadonlyArray2<'_, u8>,
        goal: &Bound<'_, PyAny>,
        options: &PyPlanOptions,
        cell_size: Option<f64>,
    ) -> PyResult<Self> {
        let cells = Cells::of(&grid);
        let map = cells.grid(cell_size)?;
        let goal = point(Endpoint::Goal, goal, &map)?;
        let options = options.inner;
        let inner = py.detach(|| DStarLite::new(&map, goal, &options))?;
        Ok(PyDStarLite {
            inner,
            expanded: 0,
            seconds: (0.0, 0.0),
        })
    }

    /// The route from `start` (the robot's cell) and its metrics.
    fn route(&mut self, py: Python<'_>, start: &Bound<'_, PyAny>) -> PyResult<PyRouteResult> {
        let start = point_within(Endpoint::Start, start, self.shape())?;
        let inner = &mut self.inner;
        let found = py.detach(|| inner.route(start))?;
        (self.expanded, self.seconds) = (found.expanded, found.seconds);
        route_result(
            py,
            start,
            (found.route, found.metrics, found.shading_dropped),
        )
    }

    /// Sets the cells of an int64 `(N, 2)` array of `(x, y)` to `value`.
    fn set_cells(
        &mut self,
        py: Python<'_>,
        cells: PyReadonlyArray2<'_, i64>,
        value: i64,
    ) -> PyResult<()> {
        let cells = cells_of(&cells, self.shape())?;
        let value = cell_value(value, &cells)?;
        let inner = &mut self.inner;
        py.detach(|| inner.set_cells(&cells, value))?;
        Ok(())
    }

    /// Replaces the map by `grid` (the same shape); only the differences are applied.
    fn update(&mut self, py: Python<'_>, grid: PyReadonlyArray2<'_, u8>) -> PyResult<()> {
        let cells = Cells::of(&grid);
        let (width, height) = self.shape();
        if cells.shape() != (width, height) {
            return Err(Error::ShapeMismatch {
                width,
                height,
                cells: cells.shape().0 * cells.shape().1,
            }
            .into());
        }
        let map = cells.grid(None)?;
        let inner = &mut self.inner;
        py.detach(|| inner.update(map.cells()))?;
        Ok(())
    }

    /// The goal `(x, y)`.
    #[getter]
    fn goal(&self) -> (usize, usize) {
        self.inner.goal()
    }

    /// A copy of the current map, uint8 `[y, x]`.
    #[getter]
    fn grid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u8>> {
        let (width, height) = self.shape();
        array_2d(py, width, height, self.inner.cells().to_vec())
    }

    /// A copy of the lattice searched (with the goal and the last start).
    #[getter]
    fn lattice<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u8>> {
        let (width, height) = self.shape();
        array_2d(py, width, height, self.inner.codes().to_vec())
    }

    /// The last route's work: `expanded` cells, `seconds` of the lattice repair and of
    /// the search.
    #[getter]
    fn last_update<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("expanded", self.expanded)?;
        let seconds = PyDict::new(py);
        seconds.set_item("lattice", self.seconds.0)?;
        seconds.set_item("search", self.seconds.1)?;
        dict.set_item("seconds", seconds)?;
        Ok(dict)
    }

    /// Bytes of the map, lattice and search state.
    #[getter]
    fn nbytes(&self) -> usize {
        self.inner.bytes()
    }
}

impl PyDStarLite {
    fn shape(&self) -> (usize, usize) {
        let lattice = self.inner.lattice();
        (lattice.width(), lattice.height())
    }
}

/// Adds the dynamic classes to `_core`.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<PyPlanner>()?;
    module.add_class::<PyDStarLite>()?;
    module.add_class::<PyRouteResult>()?;
    Ok(())
}
