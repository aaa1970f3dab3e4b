//! Bindings of planning: `plan`, `trace`, `astar`, `plan_many`, `preprocess`,
//! `goal_distance`, `border_walls`, the variant table, and the result classes.

use super::convert::{array_2d, endpoints, point, points_array, Cells};
use super::detach::{detach, LONG_FROM_CELLS};
use super::options::PyPlanOptions;
use crate::error::Endpoint;
use crate::metrics::Metrics;
use crate::planner::{self, PhaseStats, PhaseTimings};
use crate::variant::Variant;
use crate::{astar, batch, mapping, trace};
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray2, PyArray3, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Measures of one route (docs/model.md §7); lengths in metres when the map has a cell
/// size.
#[pyclass(name = "Metrics", module = "caplan._core", frozen, get_all)]
#[derive(Clone)]
pub(crate) struct PyMetrics {
    /// 1 per lateral and 1.5 per diagonal move, for every variant.
    distance: f64,
    /// Cost under the planner's own K_L / K_D.
    pub(super) cost: f64,
    /// Euclidean length (1 and sqrt(2) per move) times the cell size.
    length: f64,
    /// Moves.
    pub(super) moves: usize,
    /// Lateral moves.
    lateral: usize,
    /// Diagonal moves.
    diagonal: usize,
    /// Heading changes.
    rotations: usize,
    /// Sum of the absolute heading changes, degrees.
    turning_deg: f64,
}

impl From<Metrics> for PyMetrics {
    fn from(metrics: Metrics) -> Self {
        PyMetrics {
            distance: metrics.distance,
            cost: metrics.cost,
            length: metrics.length,
            moves: metrics.moves,
            lateral: metrics.lateral,
            diagonal: metrics.diagonal,
            rotations: metrics.rotations,
            turning_deg: metrics.turning_deg,
        }
    }
}

#[pymethods]
impl PyMetrics {
    /// The metrics as a plain dict.
    pub(crate) fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("distance", self.distance)?;
        dict.set_item("cost", self.cost)?;
        dict.set_item("length", self.length)?;
        dict.set_item("moves", self.moves)?;
        dict.set_item("lateral", self.lateral)?;
        dict.set_item("diagonal", self.diagonal)?;
        dict.set_item("rotations", self.rotations)?;
        dict.set_item("turning_deg", self.turning_deg)?;
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        format!(
            "Metrics(distance={:?}, cost={:?}, length={:?}, moves={}, lateral={}, diagonal={}, rotations={}, turning_deg={:?})",
            self.distance,
            self.cost,
            self.length,
            self.moves,
            self.lateral,
            self.diagonal,
            self.rotations,
            self.turning_deg
        )
    }
}

/// The result of one plan. Points are `(x, y)`; arrays are indexed `[y, x]`.
#[pyclass(name = "PlanResult", module = "caplan._core", frozen, get_all)]
pub struct PyPlanResult {
    /// Canonical name of the variant planned with (`"A*"` for the A* search).
    variant: String,
    /// `(x, y)` of the start.
    start: (usize, usize),
    /// `(x, y)` of the goal.
    goal: (usize, usize),
    /// `(N, 2)` int32 array of `(x, y)`, start first, goal last; `None` without a route.
    route: Option<Py<PyArray2<i32>>>,
    /// Metrics of the route; `None` without a route.
    metrics: Option<Py<PyMetrics>>,
    /// float64 `[y, x]` goal distance, `inf` where a cell has no GD.
    goal_distance: Py<PyArray2<f64>>,
    /// uint8 `[y, x]` final cell states (docs/model.md §1 codes).
    lattice: Py<PyArray2<u8>>,
    /// The shading enclosed the start or goal and was dropped (the plan is PATHP+D's).
    shading_dropped: bool,
    /// CA steps per phase: `enlarge`, `shade`, `diffuse`, `route`.
    steps: Py<PyDict>,
    /// Seconds per phase: `enlarge`, `shade`, `diffuse`, `route`.
    timings: Py<PyDict>,
    /// Cells turned virtual wall or virtual obstacle by phase 1.
    enlarged_cells: usize,
    /// Cells shaded by phase 2 (0 when dropped).
    shaded_cells: usize,
}

#[pymethods]
impl PyPlanResult {
    /// Whether a route was found.
    #[getter]
    fn found(&self) -> bool {
        self.route.is_some()
    }

    /// Everything but the arrays of cells, JSON-ready: `variant`, `start`, `goal`,
    /// `found`, `route` (a list of `[x, y]` or `None`), `metrics` (a dict or `None`),
    /// `steps`, `timings`, `enlarged_cells`, `shaded_cells`, `shading_dropped`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("variant", &self.variant)?;
        dict.set_item("start", [self.start.0, self.start.1])?;
        dict.set_item("goal", [self.goal.0, self.goal.1])?;
        route_items(&dict, &self.route, &self.metrics)?;
        dict.set_item("steps", self.steps.bind(py).copy()?)?;
        dict.set_item("timings", self.timings.bind(py).copy()?)?;
        dict.set_item("enlarged_cells", self.enlarged_cells)?;
        dict.set_item("shaded_cells", self.shaded_cells)?;
        dict.set_item("shading_dropped", self.shading_dropped)?;
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        let summary = match &self.metrics {
            Some(metrics) => {
                let metrics = metrics.get();
                format!(
                    "distance={:?}, rotations={}",
                    metrics.distance, metrics.rotations
                )
            }
            None => "no route".to_string(),
        };
        format!(
            "PlanResult(variant={:?}, start={:?}, goal={:?}, {summary})",
            self.variant, self.start, self.goal
        )
    }
}

/// Sets `found`, `route` (a list of `[x, y]` or `None`) and `metrics` (a dict or
/// `None`) in `dict`, the JSON-ready form of a result.
pub(super) fn route_items(
    dict: &Bound<'_, PyDict>,
    route: &Option<Py<PyArray2<i32>>>,
    metrics: &Option<Py<PyMetrics>>,
) -> PyResult<()> {
    let py = dict.py();
    dict.set_item("found", route.is_some())?;
    let route = match route {
        Some(route) => Some(route.bind(py).call_method0("tolist")?),
        None => None,
    };
    dict.set_item("route", route)?;
    let metrics = match metrics {
        Some(metrics) => Some(metrics.get().to_dict(py)?),
        None => None,
    };
    dict.set_item("metrics", metrics)
}

/// What a result holds besides the phases: the route and its metrics, the field and
/// the final lattice, row-major.
struct Outcome<'a> {
    variant: &'a str,
    endpoints: ((usize, usize), (usize, usize)),
    route: Option<&'a [(usize, usize)]>,
    metrics: Option<Metrics>,
    field: Vec<f64>,
    lattice: Vec<u8>,
    shading_dropped: bool,
}

/// The Python result of a plan; the arrays are new, `[y, x]`.
fn result_of(
    py: Python<'_>,
    (width, height): (usize, usize),
    outcome: Outcome<'_>,
    (stats, timings): (&PhaseStats, &PhaseTimings),
) -> PyResult<PyPlanResult> {
    let (steps, seconds) = phase_dicts(py, stats, timings)?;
    let metrics = match outcome.metrics {
        Some(metrics) => Some(Py::new(py, PyMetrics::from(metrics))?),
        None => None,
    };
    Ok(PyPlanResult {
        variant: outcome.variant.to_string(),
        start: outcome.endpoints.0,
        goal: outcome.endpoints.1,
        route: outcome.route.map(|cells| points_array(py, cells).unbind()),
        metrics,
        goal_distance: array_2d(py, width, height, outcome.field).unbind(),
        lattice: array_2d(py, width, height, outcome.lattice).unbind(),
        shading_dropped: outcome.shading_dropped,
        steps: steps.unbind(),
        timings: seconds.unbind(),
        enlarged_cells: stats.enlarged_cells,
        shaded_cells: stats.shaded_cells,
    })
}

/// The Python view of a CA plan.
fn plan_result(
    py: Python<'_>,
    endpoints: ((usize, usize), (usize, usize)),
    result: planner::Plan,
) -> PyResult<PyPlanResult> {
    let codes = result.lattice.codes();
    plan_result_with_codes(py, endpoints, result, codes)
}

/// [`plan_result`] with the codes of the plan's lattice, known already.
pub(super) fn plan_result_with_codes(
    py: Python<'_>,
    endpoints: ((usize, usize), (usize, usize)),
    result: planner::Plan,
    codes: Vec<u8>,
) -> PyResult<PyPlanResult> {
    let shape = (result.lattice.width(), result.lattice.height());
    let outcome = Outcome {
        variant: result.variant.name(),
        endpoints,
        route: result.route.as_ref().map(|route| route.cells.as_slice()),
        metrics: result.metrics,
        lattice: codes,
        field: result.field.into_values(),
        shading_dropped: result.shading_dropped,
    };
    result_of(py, shape, outcome, (&result.stats, &result.timings))
}

/// The CA steps and seconds of each phase, as dicts keyed by phase.
fn phase_dicts<'py>(
    py: Python<'py>,
    stats: &PhaseStats,
    seconds: &PhaseTimings,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
    let steps = PyDict::new(py);
    steps.set_item("enlarge", stats.enlarge_steps)?;
    steps.set_item("shade", stats.shade_steps)?;
    steps.set_item("diffuse", stats.diffuse_steps)?;
    steps.set_item("route", stats.route_steps)?;
    let timings = PyDict::new(py);
    timings.set_item("enlarge", seconds.enlarge)?;
    timings.set_item("shade", seconds.shade)?;
    timings.set_item("diffuse", seconds.diffuse)?;
    timings.set_item("route", seconds.route)?;
    Ok((steps, timings))
}

/// Plans a route on `grid` (uint8 `[y, x]`, 0 free, 1 wall, 2 obstacle) from `start` to
/// `goal`, both `(x, y)`, with `options`; `cell_size` metres a cell (lengths in cells
/// without it).
#[pyfunction]
#[pyo3(name = "plan", signature = (grid, start, goal, options, cell_size = None))]
fn py_plan(
    py: Python<'_>,
    grid: PyReadonlyArray2<'_, u8>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    options: &PyPlanOptions,
    cell_size: Option<f64>,
) -> PyResult<PyPlanResult> {
    let cells = Cells::of(&grid);
    let map = cells.grid(cell_size)?;
    let endpoints = endpoints(&map, start, goal)?;
    let options = options.inner;
    let long = map.width() * map.height() >= LONG_FROM_CELLS;
    let result = detach(py, long, || {
        planner::plan(&map, endpoints.0, endpoints.1, &options)
    })?;
    plan_result(py, endpoints, result)
}

/// Plans like `plan` and records frames of every phase for an animation: returns the
/// plan, a uint8 `[frame, y, x]` array of codes (docs/model.md §1 states, 8 lateral
/// update, 9 diagonal update, 10 earlier GD, 11 route) and one label per frame.
#[pyfunction]
#[pyo3(name = "trace", signature = (grid, start, goal, options, cell_size = None, max_frames = 300))]
fn py_trace<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
    start: &Bound<'py, PyAny>,
    goal: &Bound<'py, PyAny>,
    options: &PyPlanOptions,
    cell_size: Option<f64>,
    max_frames: usize,
) -> PyResult<(PyPlanResult, Bound<'py, PyArray3<u8>>, Vec<String>)> {
    let cells = Cells::of(&grid);
    let map = cells.grid(cell_size)?;
    let endpoints = endpoints(&map, start, goal)?;
    let options = options.inner;
    let long = map.width() * map.height() >= LONG_FROM_CELLS;
    let (result, frames) = detach(py, long, || {
        trace::trace_plan(&map, endpoints, &options, max_frames)
    })?;
    let labels = frames.iter().map(|frame| frame.label.clone()).collect();
    let count = frames.len();
    let (width, height) = cells.shape();
    let flat: Vec<u8> = frames.into_iter().flat_map(|frame| frame.cells).collect();
    let frames = Array3::from_shape_vec((count, height, width), flat)
        .expect("every frame holds width x height cells")
        .into_pyarray(py);
    Ok((plan_result(py, endpoints, result)?, frames, labels))
}

/// An optimal 8-connected A* (searching from the goal) on the lattice of PATHP+D after
/// the enlargement, with the costs of `options`: not the CA model, the comparison for
/// it. `steps["diffuse"]` counts the cells expanded.
#[pyfunction]
#[pyo3(name = "astar", signature = (grid, start, goal, options, cell_size = None))]
fn py_astar(
    py: Python<'_>,
    grid: PyReadonlyArray2<'_, u8>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    options: &PyPlanOptions,
    cell_size: Option<f64>,
) -> PyResult<PyPlanResult> {
    let cells = Cells::of(&grid);
    let map = cells.grid(cell_size)?;
    let endpoints = endpoints(&map, start, goal)?;
    let options = options.inner;
    let long = map.width() * map.height() >= LONG_FROM_CELLS;
    let found = detach(py, long, || {
        astar::astar(&map, endpoints.0, endpoints.1, &options)
    })?;
    let stats = PhaseStats {
        enlarge_steps: options.inflate,
        diffuse_steps: found.expanded,
        route_steps: found.metrics.map_or(0, |metrics| metrics.moves),
        ..PhaseStats::default()
    };
    let seconds = PhaseTimings {
        enlarge: found.seconds.0,
        diffuse: found.seconds.1,
        ..PhaseTimings::default()
    };
    let outcome = Outcome {
        variant: "A*",
        endpoints,
        route: found.route.as_ref().map(|route| route.cells.as_slice()),
        metrics: found.metrics,
        lattice: found.lattice.codes(),
        field: found.goal_distance,
        shading_dropped: false,
    };
    result_of(py, cells.shape(), outcome, (&stats, &seconds))
}

/// Plans every `(start, goal)` pair with each of `variants` (the other options from
/// `options`), in parallel with the GIL released; one dict per plan, pair-major.
#[pyfunction]
#[pyo3(name = "plan_many", signature = (grid, pairs, variants, options, cell_size = None))]
fn py_plan_many<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
    pairs: Vec<(Bound<'py, PyAny>, Bound<'py, PyAny>)>,
    variants: Vec<String>,
    options: &PyPlanOptions,
    cell_size: Option<f64>,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let variants = variants
        .iter()
        .map(|name| Variant::from_name(name))
        .collect::<Result<Vec<_>, _>>()?;
    let cells = Cells::of(&grid);
    let map = cells.grid(cell_size)?;
    let pairs = pairs
        .iter()
        .map(|(start, goal)| {
            Ok((
                point(Endpoint::Start, start, &map)?,
                point(Endpoint::Goal, goal, &map)?,
            ))
        })
        .collect::<PyResult<Vec<_>>>()?;
    let options = options.inner;
    let summaries = detach(py, true, || {
        batch::plan_many(&map, &pairs, &variants, &options)
    })?;
    summaries
        .into_iter()
        .map(|summary| {
            let row = PyDict::new(py);
            let (steps, timings) = phase_dicts(py, &summary.stats, &summary.timings)?;
            row.set_item("pair", summary.pair)?;
            row.set_item("variant", summary.variant.name())?;
            row.set_item("found", summary.route.is_some())?;
            row.set_item(
                "route",
                summary.route.map(|route| points_array(py, &route.cells)),
            )?;
            row.set_item("metrics", summary.metrics.map(PyMetrics::from))?;
            row.set_item("shading_dropped", summary.shading_dropped)?;
            row.set_item("steps", steps)?;
            row.set_item("timings", timings)?;
            Ok(row)
        })
        .collect()
}

/// The uint8 `[y, x]` states of the lattice of `options.variant` after phases 1 and 2,
/// without start or goal: the cells a comparison may draw endpoints from.
#[pyfunction]
#[pyo3(name = "preprocess")]
fn py_preprocess<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
    options: &PyPlanOptions,
) -> PyResult<Bound<'py, PyArray2<u8>>> {
    let cells = Cells::of(&grid);
    let map = cells.grid(None)?;
    let options = options.inner;
    let lattice = py.detach(|| batch::preprocess(&map, &options));
    let (width, height) = cells.shape();
    Ok(array_2d(py, width, height, lattice.codes()))
}

/// The float64 `[y, x]` goal-distance field to `goal` (`inf` where unreachable) on the
/// lattice of `options.variant` after phases 1 and 2, with the costs of `options`.
#[pyfunction]
#[pyo3(name = "goal_distance")]
fn py_goal_distance<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
    goal: &Bound<'py, PyAny>,
    options: &PyPlanOptions,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let cells = Cells::of(&grid);
    let map = cells.grid(None)?;
    let goal = point(Endpoint::Goal, goal, &map)?;
    let options = options.inner;
    let long = map.width() * map.height() >= LONG_FROM_CELLS;
    let field = detach(py, long, || planner::goal_distance(&map, goal, &options))?;
    let (width, height) = cells.shape();
    Ok(array_2d(py, width, height, field.into_values()))
}

/// The map with the blocked regions that touch its border turned into walls (1) and
/// the other blocked cells into obstacles (2).
#[pyfunction]
#[pyo3(name = "border_walls")]
fn py_border_walls<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
) -> PyResult<Bound<'py, PyArray2<u8>>> {
    let cells = Cells::of(&grid);
    let map = cells.grid(None)?;
    let walls = py.detach(|| mapping::border_walls(&map));
    let (width, height) = cells.shape();
    Ok(array_2d(py, width, height, walls))
}

/// The map with its walls told apart: the border rule, then the largest internal
/// regions walls until PATHP+D+S with `inflate` steps shades at most `share` of the free
/// cells. Returns the map, the size above which internal regions became walls (`None`
/// when the border rule sufficed) and the share shaded.
#[pyfunction]
#[pyo3(name = "auto_walls", signature = (grid, *, inflate = 1, share = 0.1))]
fn py_auto_walls<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
    inflate: usize,
    share: f64,
) -> PyResult<(Bound<'py, PyArray2<u8>>, Option<usize>, f64)> {
    let cells = Cells::of(&grid);
    let map = cells.grid(None)?;
    let long = map.width() * map.height() >= LONG_FROM_CELLS;
    let chosen = detach(py, long, || Ok(mapping::auto_walls(&map, inflate, share)))?;
    let (width, height) = cells.shape();
    Ok((
        array_2d(py, width, height, chosen.cells),
        chosen.largest_obstacle,
        chosen.shaded,
    ))
}

/// Each variant's definition, in the paper's order: `name`, `aliases`,
/// `lateral_cost`, `diagonal_cost`, `shades` (runs ECR) and `merges_walls` (walls and
/// obstacles one state).
#[pyfunction]
fn variant_table(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    Variant::ALL
        .iter()
        .map(|variant| {
            let row = PyDict::new(py);
            row.set_item("name", variant.name())?;
            row.set_item("aliases", variant.aliases().to_vec())?;
            row.set_item("lateral_cost", variant.costs().lateral())?;
            row.set_item("diagonal_cost", variant.costs().diagonal())?;
            row.set_item("shades", variant.shades())?;
            row.set_item("merges_walls", variant.merges_walls())?;
            Ok(row)
        })
        .collect()
}

/// The canonical name of a variant name or alias.
#[pyfunction]
fn canonical_variant(name: &str) -> PyResult<&'static str> {
    Ok(Variant::from_name(name)?.name())
}

/// Adds the planning functions and classes to `_core`.
pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(py_plan, module)?)?;
    module.add_function(wrap_pyfunction!(py_plan_many, module)?)?;
    module.add_function(wrap_pyfunction!(py_trace, module)?)?;
    module.add_function(wrap_pyfunction!(py_astar, module)?)?;
    module.add_function(wrap_pyfunction!(py_preprocess, module)?)?;
    module.add_function(wrap_pyfunction!(py_goal_distance, module)?)?;
    module.add_function(wrap_pyfunction!(py_border_walls, module)?)?;
    module.add_function(wrap_pyfunction!(py_auto_walls, module)?)?;
    module.add_function(wrap_pyfunction!(variant_table, module)?)?;
    module.add_function(wrap_pyfunction!(canonical_variant, module)?)?;
    module.add_class::<PyPlanResult>()?;
    module.add_class::<PyMetrics>()?;
    Ok(())
}
