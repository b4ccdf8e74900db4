//! The one safe trait a model implements. The layer owns the variable values (one slot per
//! value reference, typed and range-checked against the table before a model sees them) and
//! the FMI state machine; a model only computes.

use crate::table::TableInfo;
use crate::values::{Values, VarError};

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
    /// A read or write through a variable handle failed (a bug of the model).
    #[error("variable access: {0}")]
    Variable(#[from] VarError),
}

/// A model behind the FMI layer.
///
/// The layer calls, in order: [`Model::initialize`] when the master leaves initialisation mode
/// (and whenever outputs are read during initialisation), [`Model::update_outputs`] when inputs
/// or tunable parameters changed since the last computation and outputs are read, and
/// [`Model::do_step`] for each communication step. Inputs are held constant over a step.
pub trait Model: Send {
    /// (Re)builds the model from the parameter and start values and writes every output.
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError>;

    /// Rewrites the outputs for the current internal state and the current inputs. The
    /// default does nothing: right for a model without direct feedthrough, whose outputs change
    /// only by stepping.
    fn update_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let _ = values;
        Ok(())
    }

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

    /// Internal state not visible in `values` (e.g. integrator memories), as bytes. The default,
    /// for a model whose whole state is in its variables, is empty.
    fn save_internal(&self) -> Vec<u8> {
        Vec::new()
    }

    /// Restores what [`Model::save_internal`] wrote, after `values` has been restored. Must not
    /// change `self` when it returns an error. The default accepts only the empty internal part
    /// of the default `save_internal`.
    fn restore_internal(&mut self, values: &Values, bytes: &[u8]) -> Result<(), ModelError> {
        let _ = values;
        if bytes.is_empty() {
            Ok(())
        } else {
            Err(ModelError::InvalidState(format!(
                "{} bytes of internal state for a model that keeps none",
                bytes.len()
            )))
        }
    }
}

/// The internal part of a model whose state exists once it is initialised: `[0]` before,
/// `[1]` and what `save` appends after. Read back by [`restore_optional`].
pub fn save_optional<T>(state: Option<&T>, save: impl FnOnce(&T, &mut Vec<u8>)) -> Vec<u8> {
    match state {
        None => vec![0],
        Some(state) => {
            let mut bytes = vec![1];
            save(state, &mut bytes);
            bytes
        }
    }
}

/// Reads what [`save_optional`] wrote: `None` from `[0]`, and from `[1]` followed by `rest`
/// what `restore` makes of `rest`. A refusal of `restore`, or bytes of neither form, is an
/// [`ModelError::InvalidState`] whose sentence starts with `part` ("the controller part ...")
/// and goes on with the refusal's text (any error converts, so `restore` can use `?`).
pub fn restore_optional<T>(
    part: &str,
    bytes: &[u8],
    restore: impl FnOnce(&[u8]) -> Result<T, Box<dyn std::error::Error>>,
) -> Result<Option<T>, ModelError> {
    let refused = |why: &dyn std::fmt::Display| ModelError::InvalidState(format!("{part} {why}"));
    match bytes.split_first() {
        Some((0, [])) => Ok(None),
        Some((1, rest)) => restore(rest).map(Some).map_err(|e| refused(&e)),
        _ => Err(refused(&"is not a flag byte and a saved state")),
    }
}

/// Little-endian 8-byte word `k` of `bytes` (the caller has checked the length).
pub fn word(bytes: &[u8], k: usize) -> [u8; 8] {
    let mut w = [0u8; 8];
    w.copy_from_slice(&bytes[8 * k..8 * k + 8]);
    w
}

/// A model the shared library serves: its table and a constructor.
#[derive(Clone, Copy)]
pub struct ModelEntry {
    /// The table's description, XML and GUID (built once per process).
    pub info: fn() -> &'static TableInfo,
    /// A fresh model (before initialisation).
    pub create: fn() -> Box<dyn Model>,
}

impl ModelEntry {
    /// The entry of model `M`, created by `M::default()`, with the table behind `info`.
    pub const fn of<M: Model + Default + 'static>(info: fn() -> &'static TableInfo) -> Self {
        Self {
            info,
            create: create_default::<M>,
        }
    }

    /// The model's `modelIdentifier`.
    pub fn identifier(&self) -> &'static str {
        (self.info)().description.model_identifier
    }
}

fn create_default<M: Model + Default + 'static>() -> Box<dyn Model> {
    Box::new(M::default())
}

/// The entry among `models` whose `modelIdentifier` is `identifier`.
pub fn find(models: &[ModelEntry], identifier: &str) -> Option<ModelEntry> {
    models
        .iter()
        .find(|m| m.identifier() == identifier)
        .copied()
}
