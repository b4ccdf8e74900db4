//! The one error type of the crate: every refusal names the field that caused it.

/// Why the plant refused a parameter set, a fault, an input or a step.
///
/// Each variant names the offending field with the names used by [`crate::Params`],
/// [`crate::PropellerFault`], [`crate::Command`] and [`crate::State`], so a caller (for example
/// the FMU layer) can pass the message on unchanged.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum PlantError {
    /// A field of [`crate::Params`] is NaN, infinite or out of its physical range.
    #[error("parameter `{field}` = {value} is invalid: it must be {requirement}")]
    InvalidParameter {
        /// Name of the field in [`crate::Params`], e.g. `"m"`.
        field: &'static str,
        /// The refused value.
        value: f64,
        /// The rule it breaks, e.g. `"finite and > 0"`.
        requirement: &'static str,
    },
    /// A field of a [`crate::PropellerFault`] is NaN, infinite or out of range.
    #[error(
        "fault `{field}` of propeller {} (index {index}) = {value} is invalid: it must be \
         {requirement}",
        .index + 1
    )]
    InvalidFault {
        /// Zero-based propeller index (propeller `index + 1` in the paper's numbering).
        index: usize,
        /// Name of the field in [`crate::PropellerFault`], e.g. `"e"`.
        field: &'static str,
        /// The refused value.
        value: f64,
        /// The rule it breaks.
        requirement: &'static str,
    },
    /// An input of a step (command or wind) is NaN or infinite.
    #[error("input `{field}[{index}]` = {value} is not finite")]
    NonFiniteInput {
        /// `"f"` or `"mu"` (fields of [`crate::Command`]) or `"wind"`.
        field: &'static str,
        /// Zero-based index into that array.
        index: usize,
        /// The refused value.
        value: f64,
    },
    /// A state component is NaN or infinite.
    #[error("state `{field}` = {value} is not finite")]
    NonFiniteState {
        /// One of `x y z psi u v w r`.
        field: &'static str,
        /// The refused value.
        value: f64,
    },
    /// The step length of [`crate::Aerostat::step`] is not finite and positive.
    #[error("step length `dt` = {dt} is invalid: it must be finite and > 0")]
    InvalidStep {
        /// The refused step length in s.
        dt: f64,
    },
    /// The step would take more internal RK4 steps than [`crate::aerostat::MAX_SUBSTEPS`]:
    /// refused so that an absurd step (or a tiny `h_int`) cannot hang the caller.
    #[error(
        "a step of {dt} s would take {substeps:.3e} RK4 steps of h_int = {h_int} s, more than \
         the {max:.0e} allowed per step: use shorter steps or a larger h_int"
    )]
    TooManySubsteps {
        /// The refused step length in s.
        dt: f64,
        /// The internal step in s.
        h_int: f64,
        /// `dt / h_int`.
        substeps: f64,
        /// The limit.
        max: f64,
    },
}
