//! Errors of the controller: bad settings, bad inputs, bad steps and bad memories, each naming
//! the field.

/// Why a controller could not be built, could not take a step, or refused a memory.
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
    /// A measurement, setpoint or fault report is NaN or infinite.
    #[error("controller input `{field}[{index}]` = {value} is not finite")]
    Input {
        /// The input group (`setpoint`, `eta`, `nu`, `nu_dot`, `mu`, `known.e`, ...).
        field: &'static str,
        /// Index within the group, 1-based as in the FMU names.
        index: usize,
        /// The rejected value.
        value: f64,
    },
    /// A finite input outside its range (an efficiency loss outside [0, 1], say).
    #[error("controller input `{field}[{index}]` = {value} is out of range: {reason}")]
    InputRange {
        /// The input group.
        field: &'static str,
        /// Index within the group, 1-based as in the FMU names.
        index: usize,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A step the closed loop cannot take (not finite, not positive, too many samples).
    #[error("a step of {dt} s is refused: {reason}")]
    Step {
        /// The step, s.
        dt: f64,
        /// Why.
        reason: &'static str,
    },
    /// A memory to restore holds values no controller can have.
    #[error("the memory is refused: `{field}` {reason}")]
    Memory {
        /// The field.
        field: &'static str,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// The nominal plant parameters are invalid.
    #[error("nominal plant parameters: {0}")]
    Plant(#[from] plant::PlantError),
    /// The allocator refused its settings or input.
    #[error("allocator: {0}")]
    Allocator(#[from] allocator::AllocError),
    /// The fault identifier refused its settings, an input or a memory.
    #[error("identification: {0}")]
    Identification(#[from] crate::identification::IdentificationError),
}
