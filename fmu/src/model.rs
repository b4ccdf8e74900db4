//! The one safe trait a model implements. The layer owns the variable values (one slot per
//! value reference, typed and range-checked against the description before a model sees them)
//! and the FMI state machine; a model only computes.

use crate::description::{ModelDescription, Value};

/// The current value of every variable, indexed by value reference.
#[derive(Debug, Clone, PartialEq)]
pub struct Values(Vec<Value>);

impl Values {
    /// The start values of a description (calculated variables start at zero / false).
    pub fn start(desc: &ModelDescription) -> Self {
        Self(
            desc.variables
                .iter()
                .map(|v| {
                    v.start.unwrap_or(match v.kind {
                        crate::description::VarType::Real => Value::Real(0.0),
                        crate::description::VarType::Boolean => Value::Boolean(false),
                        _ => Value::Integer(0),
                    })
                })
                .collect(),
        )
    }

    /// Rebuilds from raw slots (the state blob); the caller checks them against the description.
    pub(crate) fn from_slots(slots: Vec<Value>) -> Self {
        Self(slots)
    }

    /// All slots in value-reference order.
    pub fn slots(&self) -> &[Value] {
        &self.0
    }

    /// Real value at `vr` (0 if the slot holds another type, which the layer's checks exclude).
    pub fn real(&self, vr: u32) -> f64 {
        match self.0.get(vr as usize) {
            Some(Value::Real(x)) => *x,
            _ => 0.0,
        }
    }

    /// Integer or enumeration value at `vr`.
    pub fn integer(&self, vr: u32) -> i32 {
        match self.0.get(vr as usize) {
            Some(Value::Integer(x)) => *x,
            _ => 0,
        }
    }

    /// Boolean value at `vr`.
    pub fn boolean(&self, vr: u32) -> bool {
        matches!(self.0.get(vr as usize), Some(Value::Boolean(true)))
    }

    /// Reals at `vr`, `vr+1`, ..., as an array (for the indexed variables `name[1]..name[N]`).
    pub fn reals<const N: usize>(&self, vr: u32) -> [f64; N] {
        std::array::from_fn(|i| self.real(vr + i as u32))
    }

    /// Writes a value into slot `vr` (out-of-range references are ignored: the layer has
    /// checked them).
    pub fn set(&mut self, vr: u32, value: Value) {
        if let Some(slot) = self.0.get_mut(vr as usize) {
            *slot = value;
        }
    }

    /// Writes a Real.
    pub fn set_real(&mut self, vr: u32, x: f64) {
        self.set(vr, Value::Real(x));
    }

    /// Writes consecutive Reals starting at `vr`.
    pub fn set_reals(&mut self, vr: u32, xs: &[f64]) {
        for (i, &x) in xs.iter().enumerate() {
            self.set_real(vr + i as u32, x);
        }
    }
}

/// Why a model refused to go on. The message is logged as one sentence by the layer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A parameter combination the model cannot accept (detected at initialisation).
    #[error("invalid parameters: {0}")]
    InvalidParameters(String),
    /// A step the model could not complete; the instance keeps its previous state.
    #[error("step failed: {0}")]
    StepFailed(String),
    /// A saved internal state that does not decode.
    #[error("invalid model state: {0}")]
    InvalidState(String),
}

/// A model behind the FMI layer: its interface table and a few hooks.
///
/// The layer calls, in order: [`Model::initialize`] when the master leaves initialisation mode
/// (and whenever outputs are read during initialisation), [`Model::update_outputs`] when inputs
/// or tunable parameters changed since the last computation and outputs are read, and
/// [`Model::do_step`] for each communication step. Inputs are held constant over a step.
pub trait Model: Send {
    /// (Re)builds the model from the parameter and start values and writes every output.
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError>;

    /// Rewrites the outputs for the current internal state and the current inputs.
    fn update_outputs(&mut self, values: &mut Values) -> Result<(), ModelError>;

    /// Advances from `time` by `step` with the inputs of `values` held, then writes the outputs
    /// (unless [`Model::outputs_lazy_after_step`]). On error the model must leave itself and
    /// `values` as they were.
    fn do_step(&mut self, values: &mut Values, time: f64, step: f64) -> Result<(), ModelError>;

    /// Whether `do_step` leaves the outputs for the layer to compute on the next read (through
    /// [`Model::update_outputs`]) instead of writing them: for a model whose outputs at the end
    /// of a step cost as much as a step and are usually replaced by the master's next inputs
    /// before anyone reads them. Default: false.
    fn outputs_lazy_after_step(&self) -> bool {
        false
    }

    /// Internal state not visible in `values` (e.g. integrator memories), as bytes. Models whose
    /// whole state is in their variables return an empty vector.
    fn save_internal(&self) -> Vec<u8>;

    /// Restores what [`Model::save_internal`] wrote, after `values` has been restored. Must not
    /// change `self` when it returns an error.
    fn restore_internal(&mut self, values: &Values, bytes: &[u8]) -> Result<(), ModelError>;
}

/// A model the shared library serves: its description and a constructor.
#[derive(Clone, Copy)]
pub struct ModelEntry {
    /// The interface table.
    pub description: fn() -> ModelDescription,
    /// A fresh model (before initialisation).
    pub create: fn() -> Box<dyn Model>,
}
