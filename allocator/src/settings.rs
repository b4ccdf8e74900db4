//! Validated allocation settings and their builder.

use crate::input::check_length;
use crate::AllocError;

/// Default thrust limit per propeller, N: the paper's f_max = 20 N (Section 5, the initial
/// condition f_i = 20 N of the fault study is the full thrust of each propeller).
pub const DEFAULT_F_MAX: f64 = 20.0;

/// Default effort weight eps, 1/N^2 relative to the axis weights.
///
/// Why 1e-4: it makes the Hessian `T' W T + eps I` positive definite, so the minimiser is unique
/// even though the paper's T (4 x 8) has a four-dimensional null space, while it moves the
/// unconstrained solution away from the minimum-norm pinv solution by only about
/// eps / sigma_min^2 relative (sigma_min^2 = 2 for the paper's T), i.e. 5e-5 (1 mN at 20 N).
/// Smaller values leave the thrust split along the null space nearly unpenalised: the Hessian's
/// condition number grows as 1/eps (3e5 here) and an interior-point solution spreads along
/// that flat valley by up to newtons at 1e-6 (measured), so the split would jitter between calls.
pub const DEFAULT_EFFORT: f64 = 1e-4;

/// Default solver tolerance (Clarabel gap and feasibility tolerances, on the scaled problem
/// whose objective Hessian has largest diagonal [`crate::OBJECTIVE_SCALE`] and whose forces are
/// in units of max f_max). 1e-7 of 20 N is 2 uN: far below any thrust resolution.
pub const DEFAULT_TOLERANCE: f64 = 1e-7;

/// Default Clarabel iteration limit: the 8-variable problems take 8 to 15 iterations; 50 leaves
/// room for hard cases and bounds the worst-case time.
pub const DEFAULT_MAX_ITER: u32 = 50;

/// Validated allocation settings. Build with [`Settings::builder`].
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub(crate) n_axes: usize,
    pub(crate) n_propellers: usize,
    pub(crate) weights: Vec<f64>,
    pub(crate) effort: f64,
    pub(crate) smoothness: f64,
    pub(crate) f_max: Vec<f64>,
    pub(crate) shortcut: bool,
    pub(crate) tolerance: f64,
    pub(crate) max_iter: u32,
    pub(crate) max_turn: f64,
    pub(crate) turn_weight: f64,
}

impl Settings {
    /// Start building settings for `n_axes` controlled axes and `n_propellers` vectored
    /// propellers (the effectiveness matrix is then `n_axes x 2 n_propellers`).
    pub fn builder(n_axes: usize, n_propellers: usize) -> SettingsBuilder {
        SettingsBuilder {
            n_axes,
            n_propellers,
            weights: None,
            effort: DEFAULT_EFFORT,
            smoothness: 0.0,
            f_max: None,
            shortcut: true,
            tolerance: DEFAULT_TOLERANCE,
            max_iter: DEFAULT_MAX_ITER,
            max_turn: f64::INFINITY,
            turn_weight: 0.0,
        }
    }
    /// Number of axes (rows of T).
    pub fn n_axes(&self) -> usize {
        self.n_axes
    }
    /// Number of propellers (T has two columns per propeller).
    pub fn n_propellers(&self) -> usize {
        self.n_propellers
    }
    /// Axis weights, the diagonal of W.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }
    /// Effort weight eps.
    pub fn effort(&self) -> f64 {
        self.effort
    }
    /// Smoothness weight lambda (0 = off).
    pub fn smoothness(&self) -> f64 {
        self.smoothness
    }
    /// Thrust limit per propeller, N.
    pub fn f_max(&self) -> &[f64] {
        &self.f_max
    }
    /// Whether the proven unconstrained shortcut ([`crate::AllocStatus::Exact`]) is tried first.
    pub fn shortcut(&self) -> bool {
        self.shortcut
    }
    /// Clarabel tolerance (scaled problem).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
    /// Clarabel iteration limit.
    pub fn max_iter(&self) -> u32 {
        self.max_iter
    }
    /// Largest change of each angle command per call, rad (`INFINITY` = no rate limit).
    pub fn max_turn(&self) -> f64 {
        self.max_turn
    }
    /// Weight of the angle-change penalty (0 = off).
    pub fn turn_weight(&self) -> f64 {
        self.turn_weight
    }
}

/// Builder of [`Settings`]; every value is checked in [`SettingsBuilder::build`].
#[derive(Clone, Debug)]
pub struct SettingsBuilder {
    n_axes: usize,
    n_propellers: usize,
    weights: Option<Vec<f64>>,
    effort: f64,
    smoothness: f64,
    f_max: Option<Vec<f64>>,
    shortcut: bool,
    tolerance: f64,
    max_iter: u32,
    max_turn: f64,
    turn_weight: f64,
}

impl SettingsBuilder {
    /// Axis weights W (the diagonal), one per axis, each finite and >= 0; default all 1.
    pub fn weights(mut self, w: &[f64]) -> Self {
        self.weights = Some(w.to_vec());
        self
    }
    /// Effort weight eps > 0 on |y|^2; default [`DEFAULT_EFFORT`].
    pub fn effort(mut self, eps: f64) -> Self {
        self.effort = eps;
        self
    }
    /// Smoothness weight lambda >= 0 on |y - y_prev|^2 (y_prev = the previous call's achieved
    /// forces, zero after [`crate::Allocator::reset`]); default 0 (off).
    pub fn smoothness(mut self, lambda: f64) -> Self {
        self.smoothness = lambda;
        self
    }
    /// Thrust limit per propeller, N, each finite and > 0; default [`DEFAULT_F_MAX`] each.
    pub fn f_max(mut self, f_max: &[f64]) -> Self {
        self.f_max = Some(f_max.to_vec());
        self
    }
    /// Try the unconstrained minimiser first and return it as [`crate::AllocStatus::Exact`] when it
    /// is feasible (default true). Turning it off forces every `Qp` call through Clarabel
    /// (useful to test and benchmark the solver path).
    pub fn shortcut(mut self, on: bool) -> Self {
        self.shortcut = on;
        self
    }
    /// Clarabel gap and feasibility tolerance on the scaled problem; default
    /// [`DEFAULT_TOLERANCE`].
    pub fn tolerance(mut self, tol: f64) -> Self {
        self.tolerance = tol;
        self
    }
    /// Clarabel iteration limit; default [`DEFAULT_MAX_ITER`].
    pub fn max_iter(mut self, n: u32) -> Self {
        self.max_iter = n;
        self
    }
    /// Largest change of each propeller's angle command per call, rad: a tilt servo of rate
    /// `mu_rate_max` sampled every `Ts` turns at most `mu_rate_max Ts`. In `Qp` each free
    /// propeller's force is kept in the sector of half-angle `min(max_turn, pi/2)` around its
    /// previous direction, and the angle command is clamped to `mu_prev +- max_turn`; `Pinv`
    /// ignores it. Must be > 0 (`INFINITY`, the default, turns it off; values >= pi change
    /// nothing).
    pub fn max_turn(mut self, rad: f64) -> Self {
        self.max_turn = rad;
        self
    }
    /// Weight w >= 0 (finite) of the `Qp` penalty `w/2 (n_i . y_i)^2` on the force component
    /// perpendicular to each free propeller's previous direction (`t^2 sin^2 da` for thrust t
    /// turned by da); default 0 (off).
    pub fn turn_weight(mut self, w: f64) -> Self {
        self.turn_weight = w;
        self
    }
    /// Check every value and return the settings.
    pub fn build(self) -> Result<Settings, AllocError> {
        let (n_axes, n_propellers) = (self.n_axes, self.n_propellers);
        if n_axes == 0 || n_propellers == 0 {
            return Err(AllocError::EmptyProblem {
                n_axes,
                n_propellers,
            });
        }
        let weights = self.weights.unwrap_or_else(|| vec![1.0; n_axes]);
        check_weights(&weights, n_axes)?;
        if !(self.effort.is_finite() && self.effort > 0.0) {
            return Err(AllocError::Effort(self.effort));
        }
        if !(self.smoothness.is_finite() && self.smoothness >= 0.0) {
            return Err(AllocError::Smoothness(self.smoothness));
        }
        let f_max = self
            .f_max
            .unwrap_or_else(|| vec![DEFAULT_F_MAX; n_propellers]);
        check_length("f_max", f_max.len(), n_propellers)?;
        if let Some((propeller, &value)) = f_max
            .iter()
            .enumerate()
            .find(|(_, f)| !(f.is_finite() && **f > 0.0))
        {
            return Err(AllocError::FMax { propeller, value });
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0 && self.tolerance <= 1e-2) {
            return Err(AllocError::Tolerance(self.tolerance));
        }
        if self.max_iter == 0 {
            return Err(AllocError::MaxIter);
        }
        if self.max_turn.is_nan() || self.max_turn <= 0.0 {
            return Err(AllocError::MaxTurn(self.max_turn));
        }
        if !(self.turn_weight.is_finite() && self.turn_weight >= 0.0) {
            return Err(AllocError::TurnWeight(self.turn_weight));
        }
        Ok(Settings {
            n_axes,
            n_propellers,
            weights,
            effort: self.effort,
            smoothness: self.smoothness,
            f_max,
            shortcut: self.shortcut,
            tolerance: self.tolerance,
            max_iter: self.max_iter,
            max_turn: self.max_turn,
            turn_weight: self.turn_weight,
        })
    }
}

/// Check axis weights: right length, finite, >= 0, not all zero.
pub(crate) fn check_weights(w: &[f64], n_axes: usize) -> Result<(), AllocError> {
    check_length("weights", w.len(), n_axes)?;
    if let Some((axis, &value)) = w
        .iter()
        .enumerate()
        .find(|(_, x)| !(x.is_finite() && **x >= 0.0))
    {
        return Err(AllocError::Weight { axis, value });
    }
    if w.iter().all(|x| *x == 0.0) {
        return Err(AllocError::WeightsAllZero);
    }
    Ok(())
}
