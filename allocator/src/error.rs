//! Errors of setup and of bad input. An allocation that cannot meet the demand is not an error:
//! it is an outcome, reported in [`crate::Allocation`].

/// Why a setting, an effectiveness matrix, a demand, a health record or a heading-search
/// parameter was refused.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum AllocError {
    /// The problem has no axes or no propellers.
    #[error("allocation problem is empty: n_axes = {n_axes}, n_propellers = {n_propellers} (both must be >= 1)")]
    EmptyProblem {
        /// Number of axes asked for.
        n_axes: usize,
        /// Number of propellers asked for.
        n_propellers: usize,
    },
    /// A per-axis or per-propeller slice has the wrong length.
    #[error("{field}: expected {expected} entries, got {got}")]
    Length {
        /// Name of the offending field (`weights`, `f_max`, `demand`, `health`, `effectiveness`).
        field: &'static str,
        /// Required length.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// An axis weight is negative or not finite.
    #[error("weights[{axis}] = {value}: an axis weight must be finite and >= 0")]
    Weight {
        /// Axis index (0-based).
        axis: usize,
        /// Value given.
        value: f64,
    },
    /// All axis weights are zero, so the objective ignores the demand.
    #[error("weights are all zero: at least one axis weight must be > 0")]
    WeightsAllZero,
    /// The effort weight is not finite or not > 0.
    #[error("effort eps = {0}: must be finite and > 0 (it makes the problem strictly convex)")]
    Effort(f64),
    /// The smoothness weight is not finite or negative.
    #[error("smoothness lambda = {0}: must be finite and >= 0")]
    Smoothness(f64),
    /// A thrust limit is not finite or not > 0.
    #[error("f_max[{propeller}] = {value}: a thrust limit must be finite and > 0 N")]
    FMax {
        /// Propeller index (0-based).
        propeller: usize,
        /// Value given.
        value: f64,
    },
    /// A solver tolerance is not finite or outside (0, 1e-2].
    #[error("tolerance = {0}: must be finite and in (0, 1e-2]")]
    Tolerance(f64),
    /// The solver iteration limit is zero.
    #[error("max_iter = 0: the solver needs at least one iteration")]
    MaxIter,
    /// The largest angle change per call is NaN or not > 0.
    #[error("max_turn = {0} rad: the largest angle change per call must be > 0 rad (infinity turns the rate limit off)")]
    MaxTurn(f64),
    /// The turn penalty weight is not finite or negative.
    #[error("turn_weight = {0}: the angle-change penalty weight must be finite and >= 0")]
    TurnWeight(f64),
    /// A row of the effectiveness matrix has the wrong length.
    #[error("effectiveness row {row}: expected {expected} columns (2 per propeller), got {got}")]
    EffectivenessRow {
        /// Row (axis) index.
        row: usize,
        /// Required number of columns, 2 n_propellers.
        expected: usize,
        /// Number of columns given.
        got: usize,
    },
    /// An entry of the effectiveness matrix is not finite.
    #[error("effectiveness[{row}][{col}] = {value}: entries must be finite")]
    EffectivenessEntry {
        /// Row (axis) index.
        row: usize,
        /// Column index, in the order [H_1..H_n, V_1..V_n].
        col: usize,
        /// Value given.
        value: f64,
    },
    /// A demand component is NaN or infinite.
    #[error("demand[{axis}] = {value}: the demanded force must be finite")]
    Demand {
        /// Axis index.
        axis: usize,
        /// Value given.
        value: f64,
    },
    /// A health field is out of range or not finite.
    #[error("health[{propeller}].{field} = {value}: {reason}")]
    Health {
        /// Propeller index.
        propeller: usize,
        /// Field name (`e`, `df`, `dmu`, `stuck`).
        field: &'static str,
        /// Value given.
        value: f64,
        /// The rule it breaks.
        reason: &'static str,
    },
    /// A memory to restore does not fit this allocator or holds non-finite numbers.
    #[error("allocator memory {field}: {reason}")]
    Memory {
        /// Offending field (`y_prev`, `mu_prev`).
        field: &'static str,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// An option of the heading search ([`crate::HeadingOptions`]), the current heading or the
    /// number of axes of a [`crate::HeadingChooser`] is out of range.
    #[error("{field} = {value}: {reason}")]
    Parameter {
        /// Field name (`grid`, `refine_steps`, `tie`, `evaluations_per_call`,
        /// `shape_tolerance`, `health_tolerance`, `psi`, `n_axes`).
        field: &'static str,
        /// Value given.
        value: f64,
        /// The rule it breaks.
        reason: &'static str,
    },
    /// Clarabel refused the problem at setup.
    #[error("clarabel setup failed: {0}")]
    Solver(String),
    /// The result was not finite (only for demands so large that the arithmetic overflows).
    #[error("allocation produced a non-finite {0}; the demand is too large for f64 arithmetic")]
    NonFinite(&'static str),
}
