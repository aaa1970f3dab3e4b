//! The compiled module `caplan._core`: thin wrappers over the pure Rust functions.

mod convert;
mod errors;
mod navigation;

use crate::batch;
use crate::diffusion::DiffusionOptions;
use crate::metrics::Metrics;
use crate::planner::{self, PhaseStats, PhaseTimings, PlanOptions, Variant};
use crate::trace;
use convert::{array_2d, grid_cells, point, points_array};
use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray2, PyArray3, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Measures of one route (SPEC §7); lengths in metres when the map has a cell size.
#[pyclass(name = "Metrics", module = "caplan._core", frozen, get_all)]
#[derive(Clone)]
pub(crate) struct PyMetrics {
    /// 1 per lateral and 1.5 per diagonal move, for every variant.
    distance: f64,
    /// Cost under the planner's own K_L / K_D.
    cost: f64,
    /// Euclidean length (1 and sqrt(2) per move) times the cell size.
    length: f64,
    /// Moves.
    moves: usize,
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
#[pyclass(name = "PlanResult", module = "caplan._core", frozen)]
struct PyPlanResult {
    /// Canonical name of the variant planned with.
    #[pyo3(get)]
    variant: String,
    /// `(x, y)` of the start.
    #[pyo3(get)]
    start: (usize, usize),
    /// `(x, y)` of the goal.
    #[pyo3(get)]
    goal: (usize, usize),
    /// `(N, 2)` int32 array of `(x, y)`, start first, goal last; `None` without a route.
    #[pyo3(get)]
    route: Option<Py<PyArray2<i32>>>,
    /// Metrics of the route; `None` without a route.
    #[pyo3(get)]
    metrics: Option<Py<PyMetrics>>,
    /// float64 `[y, x]` goal distance, `inf` where a cell has no GD.
    #[pyo3(get)]
    goal_distance: Py<PyArray2<f64>>,
    /// uint8 `[y, x]` final cell states (SPEC §1 codes).
    #[pyo3(get)]
    lattice: Py<PyArray2<u8>>,
    /// The shading enclosed the start or goal and was dropped (the plan is PATHP+D's).
    #[pyo3(get)]
    shading_dropped: bool,
    /// CA steps per phase: `enlarge`, `shade`, `diffuse`, `route`.
    #[pyo3(get)]
    steps: Py<PyDict>,
    /// Seconds per phase: `enlarge`, `shade`, `diffuse`, `route`.
    #[pyo3(get)]
    timings: Py<PyDict>,
    /// Cells turned virtual wall or virtual obstacle by phase 1.
    #[pyo3(get)]
    enlarged_cells: usize,
    /// Cells shaded by phase 2 (0 when dropped).
    #[pyo3(get)]
    shaded_cells: usize,
}

#[pymethods]
impl PyPlanResult {
    /// Whether a route was found.
    #[getter]
    fn found(&self) -> bool {
        self.route.is_some()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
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
        let _ = py;
        format!(
            "PlanResult(variant={:?}, start={:?}, goal={:?}, {summary})",
            self.variant, self.start, self.goal
        )
    }
}

/// Plans a route on `grid` (C-contiguous uint8 `[y, x]`, 0 free, 1 wall, 2 obstacle)
/// from `start` to `goal`, both `(x, y)`.
#[pyfunction]
#[pyo3(
    name = "plan",
    signature = (grid, start, goal, variant, *, inflate, kl, kd, corner_cutting, literal, cell_size, stop_at_start)
)]
#[allow(clippy::too_many_arguments)]
fn py_plan(
    py: Python<'_>,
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
    stop_at_start: bool,
) -> PyResult<PyPlanResult> {
    let variant = Variant::from_name(variant)?;
    let (width, height, cells) = grid_cells(&grid);
    let start = point("start", start, width, height)?;
    let goal = point("goal", goal, width, height)?;
    let options = plan_options(
        inflate,
        kl,
        kd,
        corner_cutting,
        literal,
        cell_size,
        stop_at_start,
    );
    let cells: &[u8] = &cells;
    let result =
        py.detach(|| planner::plan(width, height, cells, start, goal, variant, &options))?;
    plan_result(py, width, height, result)
}

/// Options of `plan` and `trace` as the core's.
#[allow(clippy::too_many_arguments)]
fn plan_options(
    inflate: usize,
    kl: Option<f64>,
    kd: Option<f64>,
    corner_cutting: bool,
    literal: bool,
    cell_size: f64,
    stop_at_start: bool,
) -> PlanOptions {
    PlanOptions {
        inflate,
        lateral_cost: kl,
        diagonal_cost: kd,
        corner_cutting,
        literal,
        cell_size,
        stop_at_start,
    }
}

/// The Python view of a plan; the arrays are new, `[y, x]`.
fn plan_result(
    py: Python<'_>,
    width: usize,
    height: usize,
    result: planner::Plan,
) -> PyResult<PyPlanResult> {
    let (steps, timings) = phase_dicts(py, &result.stats, &result.timings)?;
    let metrics = match result.metrics {
        Some(metrics) => Some(Py::new(py, PyMetrics::from(metrics))?),
        None => None,
    };
    let (start, goal) = (
        result.lattice.start().unwrap_or_default(),
        result.lattice.goal().unwrap_or_default(),
    );
    Ok(PyPlanResult {
        variant: result.variant.name().to_string(),
        start,
        goal,
        route: result
            .route
            .as_ref()
            .map(|route| points_array(py, &route.cells).unbind()),
        metrics,
        goal_distance: array_2d(py, width, height, result.field.into_values()).unbind(),
        lattice: array_2d(py, width, height, result.lattice.codes()).unbind(),
        shading_dropped: result.shading_dropped,
        steps: steps.unbind(),
        timings: timings.unbind(),
        enlarged_cells: result.stats.enlarged_cells,
        shaded_cells: result.stats.shaded_cells,
    })
}

/// Plans like `plan` and records frames of every phase for an animation: returns the
/// plan, a uint8 `[frame, y, x]` array of codes (SPEC §1 states, 8 lateral update,
/// 9 diagonal update, 10 earlier GD, 11 route) and one label per frame.
#[pyfunction]
#[pyo3(
    name = "trace",
    signature = (grid, start, goal, variant, *, inflate, kl, kd, corner_cutting, literal, cell_size, max_frames)
)]
#[allow(clippy::too_many_arguments)]
fn py_trace<'py>(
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
    max_frames: usize,
) -> PyResult<(PyPlanResult, Bound<'py, PyArray3<u8>>, Vec<String>)> {
    let variant = Variant::from_name(variant)?;
    let (width, height, cells) = grid_cells(&grid);
    let start = point("start", start, width, height)?;
    let goal = point("goal", goal, width, height)?;
    let options = plan_options(inflate, kl, kd, corner_cutting, literal, cell_size, false);
    let cells: &[u8] = &cells;
    let (result, frames) = py.detach(|| {
        trace::trace_plan(
            width, height, cells, start, goal, variant, &options, max_frames,
        )
    })?;
    let labels = frames.iter().map(|frame| frame.label.clone()).collect();
    let count = frames.len();
    let flat: Vec<u8> = frames.into_iter().flat_map(|frame| frame.cells).collect();
    let frames = Array3::from_shape_vec((count, height, width), flat)
        .expect("every frame holds width x height cells")
        .into_pyarray(py);
    Ok((plan_result(py, width, height, result)?, frames, labels))
}

/// An optimal 8-connected A* (searching from the goal, octile heuristic) on the
/// lattice after `inflate` enlargement steps: not the CA model, the comparison for it.
/// `steps["diffuse"]` counts the cells expanded.
#[pyfunction]
#[pyo3(
    name = "astar",
    signature = (grid, start, goal, *, inflate, kl, kd, corner_cutting, cell_size)
)]
#[allow(clippy::too_many_arguments)]
fn py_astar(
    py: Python<'_>,
    grid: PyReadonlyArray2<'_, u8>,
    start: (i64, i64),
    goal: (i64, i64),
    inflate: usize,
    kl: Option<f64>,
    kd: Option<f64>,
    corner_cutting: bool,
    cell_size: f64,
) -> PyResult<PyPlanResult> {
    let (width, height, cells) = grid_cells(&grid);
    let start = point("start", start, width, height)?;
    let goal = point("goal", goal, width, height)?;
    let options = plan_options(inflate, kl, kd, corner_cutting, false, cell_size, false);
    let cells: &[u8] = &cells;
    let found = py.detach(|| crate::astar::astar(width, height, cells, start, goal, &options))?;
    let stats = PhaseStats {
        enlarge_steps: inflate,
        diffuse_steps: found.expanded,
        route_steps: found.metrics.map_or(0, |metrics| metrics.moves),
        ..PhaseStats::default()
    };
    let seconds = PhaseTimings {
        enlarge: found.seconds.0,
        diffuse: found.seconds.1,
        ..PhaseTimings::default()
    };
    let (steps, timings) = phase_dicts(py, &stats, &seconds)?;
    let metrics = match found.metrics {
        Some(metrics) => Some(Py::new(py, PyMetrics::from(metrics))?),
        None => None,
    };
    Ok(PyPlanResult {
        variant: "A*".to_string(),
        start,
        goal,
        route: found
            .route
            .as_ref()
            .map(|route| points_array(py, &route.cells).unbind()),
        metrics,
        goal_distance: array_2d(py, width, height, found.goal_distance).unbind(),
        lattice: array_2d(py, width, height, found.lattice.codes()).unbind(),
        shading_dropped: false,
        steps: steps.unbind(),
        timings: timings.unbind(),
        enlarged_cells: 0,
        shaded_cells: 0,
    })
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

/// Plans every `(start, goal)` pair with every variant, in parallel with the GIL
/// released; one dict per plan, pair-major.
#[pyfunction]
#[pyo3(
    name = "plan_many",
    signature = (grid, pairs, variants, *, inflate, kl, kd, corner_cutting, literal, cell_size, stop_at_start=false)
)]
#[allow(clippy::too_many_arguments)]
fn py_plan_many<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
    pairs: Vec<((i64, i64), (i64, i64))>,
    variants: Vec<String>,
    inflate: usize,
    kl: Option<f64>,
    kd: Option<f64>,
    corner_cutting: bool,
    literal: bool,
    cell_size: f64,
    stop_at_start: bool,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let variants = variants
        .iter()
        .map(|name| Variant::from_name(name))
        .collect::<Result<Vec<_>, _>>()?;
    let (width, height, cells) = grid_cells(&grid);
    let pairs = pairs
        .into_iter()
        .map(|(start, goal)| {
            Ok((
                point("start", start, width, height)?,
                point("goal", goal, width, height)?,
            ))
        })
        .collect::<Result<Vec<_>, crate::Error>>()?;
    let options = plan_options(
        inflate,
        kl,
        kd,
        corner_cutting,
        literal,
        cell_size,
        stop_at_start,
    );
    let cells: &[u8] = &cells;
    let summaries =
        py.detach(|| batch::plan_many(width, height, cells, &pairs, &variants, &options))?;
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

/// The uint8 `[y, x]` states of a variant's lattice after phases 1 and 2, without start
/// or goal: the cells a comparison may draw endpoints from.
#[pyfunction]
#[pyo3(name = "preprocess", signature = (grid, variant, *, inflate))]
fn py_preprocess<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
    variant: &str,
    inflate: usize,
) -> PyResult<Bound<'py, PyArray2<u8>>> {
    let variant = Variant::from_name(variant)?;
    let (width, height, cells) = grid_cells(&grid);
    let cells: &[u8] = &cells;
    let lattice = py.detach(|| batch::preprocess(width, height, cells, variant, inflate))?;
    Ok(array_2d(py, width, height, lattice.codes()))
}

/// The float64 `[y, x]` goal-distance field to `goal` (`inf` where unreachable).
#[pyfunction]
#[pyo3(
    name = "goal_distance",
    signature = (grid, goal, *, kl, kd, inflate, corner_cutting, literal)
)]
#[allow(clippy::too_many_arguments)]
fn py_goal_distance<'py>(
    py: Python<'py>,
    grid: PyReadonlyArray2<'py, u8>,
    goal: (i64, i64),
    kl: f64,
    kd: f64,
    inflate: usize,
    corner_cutting: bool,
    literal: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (width, height, cells) = grid_cells(&grid);
    let goal = point("goal", goal, width, height)?;
    let options = DiffusionOptions {
        lateral_cost: kl,
        diagonal_cost: kd,
        corner_cutting,
        literal,
        stop_at: None,
    };
    let cells: &[u8] = &cells;
    let field =
        py.detach(|| planner::goal_distance(width, height, cells, goal, inflate, &options))?;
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
    let (width, height, cells) = grid_cells(&grid);
    let cells: &[u8] = &cells;
    let walls = py.detach(|| crate::mapping::border_walls(width, height, cells));
    Ok(array_2d(py, width, height, walls))
}

/// The canonical variant names, in the paper's order.
#[pyfunction]
fn variants() -> Vec<&'static str> {
    Variant::ALL.map(Variant::name).to_vec()
}

/// Each variant's definition: `name`, `aliases`, `lateral_cost`, `diagonal_cost`,
/// `shades` (runs ECR) and `merges_walls` (walls and obstacles one state).
#[pyfunction]
fn variant_table(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    Variant::ALL
        .iter()
        .map(|variant| {
            let row = PyDict::new(py);
            row.set_item("name", variant.name())?;
            row.set_item("aliases", variant.aliases().to_vec())?;
            row.set_item("lateral_cost", variant.lateral_cost())?;
            row.set_item("diagonal_cost", variant.diagonal_cost())?;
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

#[pymodule]
fn _core(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    module.add_function(wrap_pyfunction!(py_plan, module)?)?;
    module.add_function(wrap_pyfunction!(py_plan_many, module)?)?;
    module.add_function(wrap_pyfunction!(py_trace, module)?)?;
    module.add_function(wrap_pyfunction!(py_astar, module)?)?;
    module.add_function(wrap_pyfunction!(py_preprocess, module)?)?;
    module.add_function(wrap_pyfunction!(py_goal_distance, module)?)?;
    module.add_function(wrap_pyfunction!(py_border_walls, module)?)?;
    module.add_function(wrap_pyfunction!(variants, module)?)?;
    module.add_function(wrap_pyfunction!(variant_table, module)?)?;
    module.add_function(wrap_pyfunction!(canonical_variant, module)?)?;
    navigation::register(module)?;
    module.add_class::<PyPlanResult>()?;
    module.add_class::<PyMetrics>()?;
    module.add("CaplanError", py.get_type::<errors::CaplanError>())?;
    module.add("InvalidMapError", py.get_type::<errors::InvalidMapError>())?;
    module.add("EndpointError", py.get_type::<errors::EndpointError>())?;
    module.add(
        "ConvergenceError",
        py.get_type::<errors::ConvergenceError>(),
    )?;
    Ok(())
}
