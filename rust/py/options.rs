//! `caplan.PlanOptions`: the options of a plan as one frozen Python value, checked
//! once, in the core's terms ([`PlanOptions`]). Every function that plans takes it.

use crate::options::{Diffusion, PlanOptions};
use crate::variant::Variant;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyInt};

/// The options of a plan (docs/model.md §4, §6): ``variant`` (a name or alias),
/// ``inflate`` (enlargement steps), ``kl`` and ``kd`` (lateral and diagonal costs;
/// ``None`` for the variant's own), ``corner_cutting`` (whether a diagonal move may pass
/// between two blocked orthogonal cells) and ``diffusion`` (``"exact"``,
/// ``"stop-at-start"`` or ``"literal"``). Checked when made; ``replace(**changes)``
/// makes a changed copy.
#[pyclass(
    name = "PlanOptions",
    module = "caplan._core",
    frozen,
    eq,
    from_py_object
)]
#[derive(Clone, PartialEq)]
pub struct PyPlanOptions {
    pub(crate) inner: PlanOptions,
}

/// The fields, in the order of the constructor.
const FIELDS: [&str; 6] = [
    "variant",
    "inflate",
    "kl",
    "kd",
    "corner_cutting",
    "diffusion",
];

/// The largest number of enlargement steps taken (more than any map can use).
const MAX_INFLATE: u64 = u32::MAX as u64;

/// Enlargement steps from a Python int: 0 to [`MAX_INFLATE`], however large the int.
fn steps(inflate: &Bound<'_, PyAny>) -> PyResult<usize> {
    if !inflate.is_instance_of::<PyInt>() {
        return Err(PyTypeError::new_err(format!(
            "inflate must be a whole number of steps, not {inflate:?}"
        )));
    }
    match inflate.extract::<u64>() {
        Ok(steps) if steps <= MAX_INFLATE => Ok(steps as usize),
        _ => Err(crate::Error::Parameter(format!(
            "inflate must be a whole number of steps from 0 to {MAX_INFLATE}, not {inflate}"
        ))
        .into()),
    }
}

#[pymethods]
impl PyPlanOptions {
    #[new]
    #[pyo3(signature = (
        variant = "PATHP+D+S", *, inflate = None, kl = None, kd = None, corner_cutting = true,
        diffusion = "exact"
    ))]
    fn new(
        variant: &str,
        inflate: Option<&Bound<'_, PyAny>>,
        kl: Option<f64>,
        kd: Option<f64>,
        corner_cutting: bool,
        diffusion: &str,
    ) -> PyResult<Self> {
        let variant = Variant::from_name(variant)?;
        let inner = PlanOptions {
            variant,
            inflate: inflate.map(steps).transpose()?.unwrap_or(1),
            lateral_cost: kl,
            diagonal_cost: kd,
            corner_cutting,
            diffusion: Diffusion::from_name(diffusion)?,
        };
        inner.costs()?;
        Ok(PyPlanOptions { inner })
    }

    /// The canonical variant name.
    #[getter]
    fn variant(&self) -> &'static str {
        self.inner.variant.name()
    }

    /// Enlargement steps (phase 1).
    #[getter]
    fn inflate(&self) -> usize {
        self.inner.inflate
    }

    /// The lateral cost asked for (``None``: the variant's).
    #[getter]
    fn kl(&self) -> Option<f64> {
        self.inner.lateral_cost
    }

    /// The diagonal cost asked for (``None``: the variant's).
    #[getter]
    fn kd(&self) -> Option<f64> {
        self.inner.diagonal_cost
    }

    /// Whether a diagonal move may pass between two blocked orthogonal cells.
    #[getter]
    fn corner_cutting(&self) -> bool {
        self.inner.corner_cutting
    }

    /// ``"exact"``, ``"stop-at-start"`` or ``"literal"``.
    #[getter]
    fn diffusion(&self) -> &'static str {
        self.inner.diffusion.name()
    }

    /// K_L planned with: ``kl``, else the variant's.
    #[getter]
    fn lateral_cost(&self) -> PyResult<f64> {
        Ok(self.inner.costs()?.lateral())
    }

    /// K_D planned with: ``kd``, else the variant's.
    #[getter]
    fn diagonal_cost(&self) -> PyResult<f64> {
        Ok(self.inner.costs()?.diagonal())
    }

    /// A copy with the fields of ``changes`` replaced (checked as when made).
    #[pyo3(signature = (**changes))]
    fn replace(&self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let fields = self.to_dict(py)?;
        if let Some(changes) = changes {
            for (key, value) in changes.iter() {
                let name: String = key.extract()?;
                if !FIELDS.contains(&name.as_str()) {
                    return Err(PyTypeError::new_err(format!(
                        "unknown plan option {name:?}; the options are {}",
                        FIELDS.join(", ")
                    )));
                }
                fields.set_item(name, value)?;
            }
        }
        let variant = fields.get_item("variant")?.expect("a field");
        fields.del_item("variant")?;
        let made = py
            .get_type::<PyPlanOptions>()
            .call((variant,), Some(&fields))?;
        Ok(made.cast::<PyPlanOptions>()?.get().clone())
    }

    /// The fields as a dict (``variant``, ``inflate``, ``kl``, ``kd``,
    /// ``corner_cutting``, ``diffusion``).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("variant", self.variant())?;
        dict.set_item("inflate", self.inflate())?;
        dict.set_item("kl", self.kl())?;
        dict.set_item("kd", self.kd())?;
        dict.set_item("corner_cutting", self.corner_cutting())?;
        dict.set_item("diffusion", self.diffusion())?;
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        let cost = |value: Option<f64>| value.map_or("None".to_string(), |v| format!("{v:?}"));
        format!(
            "PlanOptions(variant='{}', inflate={}, kl={}, kd={}, corner_cutting={}, diffusion='{}')",
            self.variant(),
            self.inflate(),
            cost(self.kl()),
            cost(self.kd()),
            if self.corner_cutting() { "True" } else { "False" },
            self.diffusion()
        )
    }
}
