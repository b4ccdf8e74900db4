//! Errors of the controller: bad settings and bad measurements, each naming the field.

/// Why a controller could not be built or could not take a step.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum ControlError {
    /// A setting is NaN, infinite or outside its range.
    #[error("controller setting `{field}` = {value} is invalid: {reason}")]
    Setting {
        /// The setting's name (the FMU parameter name where there is one).
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A measurement or setpoint is NaN or infinite.
    #[error("controller input `{field}[{index}]` = {value} is not finite")]
    Input {
        /// The input group (`setpoint`, `eta`, `nu`, `nu_dot`, `mu`, `known.e`, ...).
        field: &'static str,
        /// Index within the group, 1-based as in the FMU names.
        index: usize,
        /// The rejected value.
        value: f64,
    },
    /// The nominal plant parameters are invalid.
    #[error("nominal plant parameters: {0}")]
    Plant(#[from] plant::PlantError),
    /// The allocator refused its settings or input.
    #[error("allocator: {0}")]
    Allocator(#[from] allocator::AllocError),
}
