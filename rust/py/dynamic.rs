//! Bindings of dynamic maps: `Planner` (the lattice and goal distance kept as cells
//! change) and `DStarLite`, over `DynamicMap`, the map changes both take, with the
//! `RouteResult` of a route alone. They work with the GIL released.

use super::convert::{array_2d, point, point_within, points_array, Cells};
use super::detach::{detach, LONG_FROM_CELLS};
use super::options::PyPlanOptions;
use super::plan::{plan_result_with_codes, route_items, PyMetrics, PyPlanResult};
use crate::dstar::DStarLite;
use crate::dynamic::changes::outside;
use crate::dynamic::update::{PhaseUpdate, Update};
use crate::dynamic::{Planner, RouteResult};
use crate::error::{Endpoint, Error};
use crate::grid::Grid;
use crate::lattice::Point;
use crate::options::PlanOptions;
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
        route_items(&dict, &self.route, &self.metrics)?;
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

/// The Python result of a route from `start`.
fn route_result(py: Python<'_>, start: Point, found: RouteResult) -> PyResult<PyRouteResult> {
    Ok(PyRouteResult {
        start,
        route: found
            .route
            .map(|route| points_array(py, &route.cells).unbind()),
        metrics: found
            .metrics
            .map(|metrics| Py::new(py, PyMetrics::from(metrics)))
            .transpose()?,
        shading_dropped: found.shading_dropped,
    })
}

/// The core object behind a `DynamicMap`.
enum Keeper {
    Planner(Box<Planner>),
    DStarLite(Box<DStarLite>),
}

impl Keeper {
    fn shape(&self) -> (usize, usize) {
        match self {
            Keeper::Planner(planner) => planner.shape(),
            Keeper::DStarLite(search) => search.shape(),
        }
    }

    fn cells(&self) -> &[u8] {
        match self {
            Keeper::Planner(planner) => planner.cells(),
            Keeper::DStarLite(search) => search.cells(),
        }
    }

    fn codes(&self) -> &[u8] {
        match self {
            Keeper::Planner(planner) => planner.codes(),
            Keeper::DStarLite(search) => search.codes(),
        }
    }

    fn set_cells(&mut self, cells: &[Point], value: u8) -> Result<(), Error> {
        match self {
            Keeper::Planner(planner) => planner.set_cells(cells, value).map(|_| ()),
            Keeper::DStarLite(search) => search.set_cells(cells, value),
        }
    }

    fn update(&mut self, cells: &[u8]) -> Result<(), Error> {
        match self {
            Keeper::Planner(planner) => planner.update(cells).map(|_| ()),
            Keeper::DStarLite(search) => search.update(cells),
        }
    }

    /// Whether a route may take long: a large map, and a field to diffuse or a first
    /// search.
    fn long(&self) -> bool {
        let (width, height) = self.shape();
        width * height >= LONG_FROM_CELLS
            && match self {
                Keeper::Planner(planner) => !planner.keeps_field(),
                Keeper::DStarLite(search) => !search.searched(),
            }
    }
}

/// A map that changes, kept by a `Planner` or a `DStarLite`: the changes both take.
#[pyclass(name = "DynamicMap", module = "caplan._core", subclass)]
pub struct PyDynamicMap {
    keeper: Keeper,
}

/// The map `grid` of `cell_size` metres a cell, towards `goal`, with `options`, made
/// into the core's `make` with the GIL released.
fn made<T: Send>(
    py: Python<'_>,
    grid: &PyReadonlyArray2<'_, u8>,
    (goal, options, cell_size): (&Bound<'_, PyAny>, &PyPlanOptions, Option<f64>),
    make: fn(&Grid<'_>, Point, &PlanOptions) -> Result<T, Error>,
) -> PyResult<T> {
    let cells = Cells::of(grid);
    let map = cells.grid(cell_size)?;
    let goal = point(Endpoint::Goal, goal, &map)?;
    let options = options.inner;
    let long = map.width() * map.height() >= LONG_FROM_CELLS;
    detach(py, long, || make(&map, goal, &options))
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

#[pymethods]
impl PyDynamicMap {
    /// Sets the cells of an int64 `(N, 2)` array of `(x, y)` to `value` (0 free, 1
    /// wall, 2 obstacle); nothing changes when a change is refused.
    fn set_cells(
        &mut self,
        py: Python<'_>,
        cells: PyReadonlyArray2<'_, i64>,
        value: i64,
    ) -> PyResult<()> {
        let cells = cells_of(&cells, self.keeper.shape())?;
        let value = match u8::try_from(value) {
            Ok(code @ 0..=2) => code,
            _ => {
                let (x, y) = cells.first().copied().unwrap_or_default();
                return Err(Error::BadCellValue { x, y, value }.into());
            }
        };
        let keeper = &mut self.keeper;
        Ok(py.detach(|| keeper.set_cells(&cells, value))?)
    }

    /// Replaces the map by `grid` (the same shape); only the differences are applied.
    fn update(&mut self, py: Python<'_>, grid: PyReadonlyArray2<'_, u8>) -> PyResult<()> {
        let cells = Cells::of(&grid);
        let (width, height) = self.keeper.shape();
        if cells.shape() != (width, height) {
            return Err(Error::ShapeMismatch {
                width,
                height,
                cells: cells.shape().0 * cells.shape().1,
            }
            .into());
        }
        let map = cells.grid(None)?;
        let keeper = &mut self.keeper;
        Ok(py.detach(|| keeper.update(map.cells()))?)
    }

    /// The route from `start` (the robot's cell) and its metrics (the planner's
    /// without copying its field and lattice).
    fn route(&mut self, py: Python<'_>, start: &Bound<'_, PyAny>) -> PyResult<PyRouteResult> {
        let start = point_within(Endpoint::Start, start, self.keeper.shape())?;
        let keeper = &mut self.keeper;
        // Calls that diffuse a whole field or search from scratch run where Ctrl-C
        // stops them; the others end within milliseconds.
        let long = keeper.long();
        let found = detach(py, long, || match keeper {
            Keeper::Planner(planner) => planner.route(start),
            Keeper::DStarLite(search) => search.route(start),
        })?;
        route_result(py, start, found)
    }

    /// A copy of the current map, uint8 `[y, x]`.
    #[getter]
    fn grid<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u8>> {
        let (width, height) = self.keeper.shape();
        array_2d(py, width, height, self.keeper.cells().to_vec())
    }

    /// A copy of the lattice after phases 1 and 2, uint8 `[y, x]` codes of
    /// docs/model.md §1 (the planner's with the goal and no start; D* Lite's with the
    /// last start too).
    #[getter]
    fn lattice<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u8>> {
        let (width, height) = self.keeper.shape();
        array_2d(py, width, height, self.keeper.codes().to_vec())
    }
}

impl PyDynamicMap {
    fn planner(&mut self) -> PyResult<&mut Planner> {
        match &mut self.keeper {
            Keeper::Planner(planner) => Ok(planner),
            Keeper::DStarLite(_) => Err(pyo3::exceptions::PyTypeError::new_err("not a Planner")),
        }
    }

    fn search(&mut self) -> PyResult<&mut DStarLite> {
        match &mut self.keeper {
            Keeper::DStarLite(search) => Ok(search),
            Keeper::Planner(_) => Err(pyo3::exceptions::PyTypeError::new_err("not a DStarLite")),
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
#[pyclass(name = "Planner", module = "caplan._core", extends = PyDynamicMap, subclass)]
pub struct PyPlanner;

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
    ) -> PyResult<PyClassInitializer<Self>> {
        let keeper = Keeper::Planner(Box::new(made(
            py,
            &grid,
            (goal, options, cell_size),
            Planner::new,
        )?));
        Ok(PyClassInitializer::from(PyDynamicMap { keeper }).add_subclass(PyPlanner))
    }

    /// The plan from `start`, a `PlanResult` as `caplan.plan` returns it.
    fn plan(mut slf: PyRefMut<'_, Self>, start: &Bound<'_, PyAny>) -> PyResult<PyPlanResult> {
        let py = slf.py();
        let planner = slf.as_super().planner()?;
        let start = point_within(Endpoint::Start, start, planner.shape())?;
        let long =
            planner.shape().0 * planner.shape().1 >= LONG_FROM_CELLS && !planner.keeps_field();
        let (result, codes) = detach(py, long, || planner.plan_and_codes(start, true))?;
        let codes = codes.unwrap_or_else(|| result.lattice.codes());
        plan_result_with_codes(py, (start, planner.goal()), result, codes)
    }

    /// The goal `(x, y)`; setting it repairs the lattice and diffuses a new field.
    #[getter]
    fn get_goal(mut slf: PyRefMut<'_, Self>) -> PyResult<(usize, usize)> {
        Ok(slf.as_super().planner()?.goal())
    }

    #[setter]
    fn set_goal(mut slf: PyRefMut<'_, Self>, goal: &Bound<'_, PyAny>) -> PyResult<()> {
        let py = slf.py();
        let planner = slf.as_super().planner()?;
        let goal = point_within(Endpoint::Goal, goal, planner.shape())?;
        py.detach(|| planner.set_goal(goal).map(|_| ()))?;
        Ok(())
    }

    /// The plan options.
    #[getter]
    fn options(mut slf: PyRefMut<'_, Self>) -> PyResult<PyPlanOptions> {
        let inner = *slf.as_super().planner()?.options();
        Ok(PyPlanOptions { inner })
    }

    /// A copy of the goal distance of the lattice without a start, float64 `[y, x]`.
    #[getter]
    fn goal_distance(mut slf: PyRefMut<'_, Self>) -> PyResult<Bound<'_, PyArray2<f64>>> {
        let py = slf.py();
        let planner = slf.as_super().planner()?;
        let (width, height) = planner.shape();
        let long =
            planner.shape().0 * planner.shape().1 >= LONG_FROM_CELLS && !planner.keeps_field();
        let field = detach(py, long, || planner.goal_distance())?;
        Ok(array_2d(py, width, height, field.into_values()))
    }

    /// What the last change did, phase by phase, and how the last plan was made.
    #[getter]
    fn last_update(mut slf: PyRefMut<'_, Self>) -> PyResult<Bound<'_, PyDict>> {
        let py = slf.py();
        update_dict(py, slf.as_super().planner()?.last_update())
    }

    /// Bytes of the map, lattice and field the planner keeps.
    #[getter]
    fn nbytes(mut slf: PyRefMut<'_, Self>) -> PyResult<usize> {
        Ok(slf.as_super().planner()?.bytes())
    }
}

/// D* Lite (Koenig and Likhachev, 2002) on the planner's lattice, costs and corner
/// rule, searching from the goal and repairing its search as cells change and the
/// robot moves: the baseline of `Planner`. Made by `caplan.DStarLite`.
#[pyclass(name = "DStarLite", module = "caplan._core", extends = PyDynamicMap, subclass)]
pub struct PyDStarLite;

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
    ) -> PyResult<PyClassInitializer<Self>> {
        let made = made(py, &grid, (goal, options, cell_size), DStarLite::new);
        let map = PyDynamicMap {
            keeper: Keeper::DStarLite(Box::new(made?)),
        };
        Ok(PyClassInitializer::from(map).add_subclass(PyDStarLite))
    }

    /// The goal `(x, y)`.
    #[getter]
    fn goal(mut slf: PyRefMut<'_, Self>) -> PyResult<(usize, usize)> {
        Ok(slf.as_super().search()?.goal())
    }

    /// The last route's work: `expanded` cells, `seconds` of the lattice repair and of
    /// the search.
    #[getter]
    fn last_update(mut slf: PyRefMut<'_, Self>) -> PyResult<Bound<'_, PyDict>> {
        let py = slf.py();
        let stats = slf.as_super().search()?.last_search();
        let dict = PyDict::new(py);
        dict.set_item("expanded", stats.expanded)?;
        let seconds = PyDict::new(py);
        seconds.set_item("lattice", stats.seconds.0)?;
        seconds.set_item("search", stats.seconds.1)?;
        dict.set_item("seconds", seconds)?;
        Ok(dict)
    }

    /// Bytes of the map, lattice and search state.
    #[getter]
    fn nbytes(mut slf: PyRefMut<'_, Self>) -> PyResult<usize> {
        Ok(slf.as_super().search()?.bytes())
    }
}

/// Adds the dynamic classes to `_core`.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<PyDynamicMap>()?;
    module.add_class::<PyPlanner>()?;
    module.add_class::<PyDStarLite>()?;
    module.add_class::<PyRouteResult>()?;
    Ok(())
}
