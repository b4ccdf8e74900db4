//! Fault identification without being told (the paper's future work, section 5): thrust
//! offsets, efficiency losses, stuck angles and the wind, from what the controller measures.
//!
//! The paper's observer (eq 18-21) explains every acceleration residual as a thrust offset and
//! is told the efficiency losses and stuck angles. Here the same residual force of eq (14),
//! `z = M Xdot_r - F_GB - F_I`, is explained by the exact actuator model (eq 10, 12) and the
//! drag of the airspeed, with `theta = (df_1..4, e_1..4, wind_x, wind_y, wind_z)` unknown:
//!
//! `z = F_A(X, psi, wind) + sum_i (1 - e_i) max(f_i + df_i, 0) b_i(mu_i) + noise`
//!
//! (`b_i` the column of `T S_f`, eq 16, at the measured angle, [`model`]). Two estimators run
//! side by side:
//!
//! - [`Identifier`]'s parameter filter: an extended Kalman filter on `theta` with random-walk
//!   parameters, a prior that caps every variance, a one-sided treatment of the thrust kink
//!   and a change detector that re-opens the propeller parameters after a fault step (see
//!   `control/README.md`, "Fault identification and observability", for the design, the
//!   alternatives and the observability analysis);
//! - a stuck detector on the measured angles ([`stuck`]), which needs no force model.
//!
//! [`observability`] gives the Fisher information of a sample and of a window (which
//! parameters the physics lets one see), [`excitation`] the null-space perturbation that
//! makes the invisible ones visible without moving the aerostat.

pub mod excitation;
pub mod loss;
pub mod model;
pub mod observability;
pub mod stuck;

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::check::{check_finite, check_rules, Rule, NON_NEGATIVE, POSITIVE};
use crate::controller::Measurement;
use loss::LossTest;
use model::{linearise_gains, Gains, Linearisation, Theta, C, G, G_MIN, N_THETA, WIND};
use plant::{Command, Params, N_PROPELLERS};
use stuck::{StuckSettings, StuckTracker};

type Cov = SMatrix<f64, N_THETA, N_THETA>;
type Vec11 = SVector<f64, N_THETA>;

/// Why the identifier refused a setting, an input or a memory.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum IdentificationError {
    /// A setting is NaN, infinite or out of range.
    #[error("identification setting `{field}` = {value} is invalid: {reason}")]
    Setting {
        /// The setting's name.
        field: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A measurement or command is NaN or infinite.
    #[error("identification input `{field}[{index}]` = {value} is not finite")]
    Input {
        /// The input group (`eta`, `nu`, `nu_dot`, `mu`, `f_cmd`, `mu_cmd`).
        field: &'static str,
        /// Index within the group, 1-based as in the FMU names.
        index: usize,
        /// The rejected value.
        value: f64,
    },
    /// A restored memory holds a value out of range.
    #[error("identification memory `{field}` = {value} is invalid: {reason}")]
    Memory {
        /// The field, with its indices (`covariance[3][5]`, `theta.e[2]`, ...), 1-based.
        field: String,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// The nominal plant parameters are invalid.
    #[error("nominal plant parameters: {0}")]
    Plant(#[from] plant::PlantError),
}

/// Largest thrust offset the filter will hold, as a multiple of `f_max`: an offset beyond ten
/// times the largest command is no longer an offset but a broken model, and the bound keeps the
/// state finite whatever the data.
pub const DF_LIMIT_FACTOR: f64 = 10.0;
/// The range of the filter's gain `g = 1 - e`. The filter estimates `g` unconstrained and
/// reports `e_hat = clamp(1 - g, 0, 1)`: a healthy propeller's gain lies on the bound `g = 1`,
/// and a filter that clamps (or projects) its state there pushes the coordinates correlated
/// with `g` along the data at every sample where the noise or the prior carries `g` beyond 1;
/// on a noise-free thrust ramp the repeated projection drove the estimate away from the data
/// until it diverged. [-0.5, 1.5] is only a safety net, half a nominal gain beyond either
/// physical bound.
pub const GAIN_RANGE: (f64, f64) = (-0.5, 1.5);
/// Largest wind component the filter will hold, m/s: 50 m/s is a storm in which no aerostat
/// of this size flies (the drag at 50 m/s, 0.5 rho Cd A v^2 = 6.8 kN, is 85 times the thrust
/// of all four propellers).
pub const WIND_LIMIT: f64 = 50.0;

/// Settings of the [`Identifier`]. Defaults: see each constant; `nominal` the controller's
/// model, `ts` = 0.01 s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IdentificationSettings {
    /// The nominal plant model (mass matrix, T, drag, buoyancy, f_max), the controller's.
    pub nominal: Params,
    /// Sample period Ts, s.
    pub ts: f64,
    /// Assumed standard deviation of the accelerometer noise on each of `udot ... rdot`,
    /// m/s^2 (rad/s^2 for `rdot`), > 0: the measurement noise of the filter is
    /// `R = diag(M_j accel_noise)^2`.
    pub accel_noise: f64,
    /// Prior standard deviation of each thrust offset, N (prior mean 0); also the cap of its
    /// posterior standard deviation.
    pub prior_df: f64,
    /// Prior standard deviation of each efficiency loss (prior mean 0); also its cap.
    pub prior_e: f64,
    /// Prior standard deviation of each horizontal wind component, m/s (prior mean 0); also
    /// its cap.
    pub prior_wind: f64,
    /// Prior standard deviation of the vertical wind, m/s (prior mean 0); also its cap.
    pub prior_wind_z: f64,
    /// Random-walk rate of the thrust offsets, N / sqrt(s): how fast they may drift.
    pub drift_df: f64,
    /// Random-walk rate of the efficiency losses, 1 / sqrt(s).
    pub drift_e: f64,
    /// Random-walk rate of the wind, m/s / sqrt(s).
    pub drift_wind: f64,
    /// Memory of the change detector, s (the time constant of its moving average).
    pub change_window: f64,
    /// Memory of the change detector's fast window, s: a step that the filter would absorb
    /// within a few samples (see [`DEFAULT_CHANGE_WINDOW_FAST`]) is tested over this window as
    /// well as over `change_window` and over the single sample, each against
    /// `change_threshold`.
    #[serde(default = "default_change_window_fast")]
    pub change_window_fast: f64,
    /// Threshold of the change detector's chi-square statistic (4 degrees of freedom).
    pub change_threshold: f64,
    /// When a change is detected every thrust offset's standard deviation is raised to at
    /// least this, N.
    pub boost_df: f64,
    /// The second hypothesis of a detected change raises every efficiency loss's standard
    /// deviation to at least this, along the direction that keeps the propeller's thrust at
    /// the sample's command (`dc = -f dg`): the step itself is the offset's to explain.
    pub boost_e: f64,
    /// A propeller predicted off is taken as on when the moving average (memory
    /// `change_window`) of the force along its direction exceeds this many standard
    /// deviations of that average.
    pub escape_sigma: f64,
    /// A propeller's gain `g = 1 - e` learns only while its predicted linear thrust `g f + c`
    /// exceeds this margin, N: near the kink a propeller that crosses `f + df = 0` looks to a
    /// linear fit like a reduced gain.
    pub kink_margin: f64,
    /// A propeller learns from a sample (statistically linearised at its kink) only while the
    /// probability that it is on, `P(g f + c > 0)` under the current covariance, is at least
    /// this; below, its whole thrust variance counts as noise and it learns only through the
    /// escape test.
    pub min_on_probability: f64,
    /// Most Gauss-Newton iterations of each sample's update (1 is the plain extended Kalman
    /// filter).
    pub iterations: u32,
    /// Memory of each propeller's loss test, s ([`loss`]).
    #[serde(default = "default_loss_window")]
    pub loss_window: f64,
    /// Threshold of the loss test's statistic (chi-square with one degree of freedom).
    #[serde(default = "default_loss_threshold")]
    pub loss_threshold: f64,
    /// When a propeller's loss test fires, the standard deviation of its loss is raised to at
    /// least this along the direction of a new loss at the same offset (`dc = df dg`); also
    /// the cap of every loss's standard deviation when above `prior_e`.
    #[serde(default = "default_boost_loss")]
    pub boost_loss: f64,
    /// After a detected change the filter follows two hypotheses for this long, s: the
    /// offsets re-opened alone (the one reported) and the offsets and the losses re-opened
    /// (`boost_e`); 0 re-opens both at once, with no decision.
    #[serde(default = "default_decision_window")]
    pub decision_window: f64,
    /// The second hypothesis replaces the first at the end of the window (or at the next
    /// change) when twice its log-likelihood advantage over the window exceeds this.
    #[serde(default = "default_decision_threshold")]
    pub decision_threshold: f64,
    /// The first this many seconds after the change do not count in the decision, s: the step
    /// itself is absorbed then, and the hypothesis with more freedom (the second) explains
    /// any large innovation better, whether or not a loss explains what follows.
    #[serde(default = "default_decision_delay")]
    pub decision_delay: f64,
    /// A thrust command that changes by more than this in one sample, N, arms the jump test
    /// for `jump_window`: the innovation the samples would have had with the gains held where
    /// they were before the jump, averaged over the change detector's two windows and tested
    /// like them. 0 turns it off.
    #[serde(default = "default_jump_threshold")]
    pub jump_threshold: f64,
    /// How long the jump test stays armed after the last jump, s.
    #[serde(default = "default_jump_window")]
    pub jump_window: f64,
    /// The loss tests wait this long after a detected change before they test again, s: while
    /// the re-opened offsets converge the commands move with them, and the innovation follows
    /// the loop's reaction, which a slope test takes for a loss.
    #[serde(default = "default_loss_delay")]
    pub loss_delay: f64,
    /// The stuck detector's settings.
    pub stuck: StuckSettings,
}

/// Default `accel_noise`, m/s^2: 0.02, the noise level of the noise cases; with
/// noise-free data it only sets how strongly each sample is weighted against the drift.
pub const DEFAULT_ACCEL_NOISE: f64 = 0.02;
/// Default `prior_df`, N: 5 N, the largest offset of the paper's schedule (section 4.2.3) and
/// of the soak's uniform [-5, 5] draws.
pub const DEFAULT_PRIOR_DF: f64 = 5.0;
/// Default `prior_e`: 0.05. A healthy propeller's efficiency is within a few per cent of
/// nominal, and an offset and a loss can only be told apart while the thrust varies: with a
/// wider prior a loss is "found" whenever the thrust commands move a little under noise (with
/// 0.1 the healthy losses of the paper scenario reached 0.15-0.2 at 0.02 m/s^2 of accelerometer
/// noise; with 0.05 they stay at 0.05-0.10 with the excitation, 0.13-0.15 without), and a real
/// loss is still found as soon as the data show it (the prior's information, 400, is that of a
/// few seconds of a 1 N thrust modulation).
pub const DEFAULT_PRIOR_E: f64 = 0.05;
/// Default `prior_wind`, m/s: 3 m/s, the strongest wind of the soak schedule.
pub const DEFAULT_PRIOR_WIND: f64 = 3.0;
/// Default `prior_wind_z`, m/s: 0.5 m/s. Near the ground vertical air motion is a small
/// fraction of the horizontal wind (the soak's is 0.3 m/s), and a looser prior costs the
/// vertical force its value: the drag's curvature `2 k_v` = 9.1 N/(m/s)^2 turns a vertical
/// wind uncertainty `s` into a force uncertainty of about `k_v s^2 sqrt(2)`, 1.6 N at 0.5 m/s
/// but 58 N at 3 m/s.
pub const DEFAULT_PRIOR_WIND_Z: f64 = 0.5;
/// Default `drift_df`, N / sqrt(s): 0.01, so an offset that is seen at every sample settles
/// with a time constant of about 20 s between changes (the change detector handles steps).
pub const DEFAULT_DRIFT_DF: f64 = 0.01;
/// Default `drift_e`, 1 / sqrt(s): 0.001. A loss is a slow fault between changes (wear, icing):
/// its variance grows to the prior's 0.05^2 in 2500 s without data, so what was learnt is kept
/// through long hovers, while the change detector re-opens it at a step.
pub const DEFAULT_DRIFT_E: f64 = 0.001;
/// Default `drift_wind`, m/s / sqrt(s): 0.02. At hover in a wind a common loss of all four
/// propellers and the wind's magnitude are one direction that neither the hover nor the
/// null-space excitation shows: the thrusts balance the drag, so a common loss `e` misplaces
/// `e F_A`, and a wind error `dw` along the wind `2 k_h |w| dw = 2 F_A dw / |w|` (`e = 2 dw /
/// |w|`); a common gain scales the excitation too, which then still leaks nothing (`(1 - e) T
/// dy = 0`). While the wind changes, its change goes into whichever of the two the random
/// walks let move faster. With 0.005 the wind estimate lagged the soak's ramps (up to 0.01 m/s
/// per second) by 0.15 m/s and the four losses took the rest, 0.1 together at 2.5 m/s within
/// 500 s of hover without any loss. 0.02 m/s / sqrt(s) lets the random walk cover such a ramp
/// over `(0.02 / 0.01)^2` = 4 s, so the wind follows it (within 0.01-0.05 m/s in the soak)
/// and the losses stay put; at a fault step the wind's variance still grows by only 4e-4
/// (m/s)^2 per second against the offsets' re-opened 9 N^2, so it does not jump.
pub const DEFAULT_DRIFT_WIND: f64 = 0.02;
/// Default `change_window`, s: half a second, 50 samples at Ts = 0.01 s. At 0.02 m/s^2 of
/// noise a single axis measures a force to 1.7 N per sample, 0.24 N over the window, so a 1 N
/// step of an offset shows within it, while the window is short against the 45 s the issue
/// allows for re-convergence.
pub const DEFAULT_CHANGE_WINDOW: f64 = 0.5;
/// Default `change_window_fast`, s: 0.05 s, five samples at Ts = 0.01 s. A thrust step on a
/// propeller at a high command is absorbed by its gain within a few samples (the gain's thrust
/// uncertainty `sigma_g f` grows with the command, and at a constant command an offset and a
/// loss are told apart only by their priors, observability point 2), after which the
/// half-second average no longer sees it; five samples see it while it is still unexplained.
pub const DEFAULT_CHANGE_WINDOW_FAST: f64 = 0.05;
/// Default `change_threshold`: 40, far in the tail of chi-square(4) (p about 1e-7 per
/// independent window).
pub const DEFAULT_CHANGE_THRESHOLD: f64 = 40.0;
/// Default `boost_df`, N: 3 N: the paper's steps change an offset by up to 7 N (propeller 4 at
/// 50 s), within 2.5 standard deviations.
pub const DEFAULT_BOOST_DF: f64 = 3.0;
/// Default `boost_e`: 0.15, for the second hypothesis of a change (the losses re-opened along
/// the direction that keeps each thrust at the command, see [`IdentificationSettings::
/// decision_window`]). With the prior's 0.05 a new loss of 0.3 is anchored six standard
/// deviations away and reaches only half of it in 20 s (issue 11's loss case: 0.16 at 50 s);
/// with 0.15 the data of 20 s of excitation outweigh the anchor nine to one (0.28 at 60 s),
/// while 0.3 let the transients after the paper's later steps push healthy losses to 0.08.
pub const DEFAULT_BOOST_E: f64 = 0.15;
/// Default `escape_sigma`: 3 standard deviations (with the defaults, a force of 0.3 N along
/// the propeller's direction, held for about half a second).
pub const DEFAULT_ESCAPE_SIGMA: f64 = 3.0;
/// Default `kink_margin`, N: 1 N, 5 % of f_max: twice the thrust to which a 1 N budget of the
/// excitation may lower a propeller, and well above the noise of a single thrust over a
/// half-second (0.1-0.3 N).
pub const DEFAULT_KINK_MARGIN: f64 = 1.0;
/// Default `min_on_probability`: 0, every propeller that may be on learns, statistically
/// linearised. Not learning below 1/2 keeps a propeller that sits at its kink from claiming to
/// know its offset, but its unexplained thrust (a fraction of a newton, below the escape test)
/// then leaks into the others at every sample; in the closed-loop cases the leak did more harm
/// (see `control/README.md`).
pub const DEFAULT_MIN_ON_PROBABILITY: f64 = 0.0;
/// Default `decision_window`, s: 20 s. A loss `dg` of a propeller whose thrust the excitation
/// swings by `A` (rms) along a direction measured with the noise `sigma` gains the second
/// hypothesis `dg^2 A^2 n / (2 sigma^2)` of log-likelihood over `n` samples: 30 % on a tilted
/// propeller swung by 1 N (the paper's propeller 3 from 30 s) about 20 in 20 s, while a step
/// that a loss does not explain gains it nothing but what its extra freedom fits of the noise.
pub const DEFAULT_DECISION_WINDOW: f64 = 20.0;
/// Default `decision_threshold`: 20, twice the log-likelihood ratio, far in the tail of the
/// chi-square with four degrees of freedom (the four re-opened losses; p about 5e-4).
pub const DEFAULT_DECISION_THRESHOLD: f64 = 20.0;
/// Default `decision_delay`, s: 1 s, twice the change detector's window. Counted from the
/// change, a soak's fault-set step (four new offsets, up to 8 N each, against the 3 N the
/// offsets are re-opened to) favoured the second hypothesis by 20 within a second and put
/// losses of 0.2-0.4 on healthy propellers.
pub const DEFAULT_DECISION_DELAY: f64 = 1.0;
/// Default `jump_threshold`, N per sample: 0.5 N. The null-space excitation and the probes
/// move a command by at most about 0.03 N per 10 ms sample and tracking by hundredths to
/// tenths of a newton (the paper scenario's 99.9th percentile is 0.2-0.4 N); a new setpoint
/// or a re-identified offset moves it by newtons at once. Why the test: at a constant command
/// an offset and a loss are told apart only by the covariance, and at a command far from the
/// ones the gains were learnt at (a jump to `f_max`) the gain's correlation with the offset
/// turns a thrust step into a slope; a soak fault-set change in the sample of a new setpoint
/// was missed by the change detector at chi-square 37.7 (threshold 40) and ended as a false
/// loss of 0.23 (control/README.md, the estimator).
pub const DEFAULT_JUMP_THRESHOLD: f64 = 0.5;
/// Default `jump_window`, s: 2 s, four of the change detector's windows: a gain that absorbs
/// a step does so within about a second.
pub const DEFAULT_JUMP_WINDOW: f64 = 2.0;
/// At an adoption, a loss of the second hypothesis closer than this many of its standard
/// deviations to the reported filter's counts as not measured by it.
const UNMEASURED_LOSS: f64 = 2.0;
/// Default `loss_delay`, s: 1 s, like `decision_delay`: the re-opened offsets converge
/// within it (their standard deviations fall from 3 N to tenths of a newton). Without it, 24
/// simulated hours without losses ended with false losses of 0.14-0.15 on three schedule
/// seeds out of three, each a loss test firing in the second after a fault-set change.
pub const DEFAULT_LOSS_DELAY: f64 = 1.0;
/// Default `loss_window`, s: 10 s, five periods of the default excitation. A loss `dg` of a
/// propeller whose command swings by `A` N (rms `A / sqrt 2`) along a direction measured with
/// the noise `sigma` N gives the statistic `dg^2 A^2 n / (2 sigma^2)` after `n` samples of the
/// window: 30 % on a vertical propeller swung by 1 N at 0.02 m/s^2 (`sigma` = 1.7 N) reaches
/// 25 in about 13 s, a tilted one (the yaw row, `sigma` = 0.25 N per newton of thrust) in well
/// under a second.
pub const DEFAULT_LOSS_WINDOW: f64 = 10.0;
/// Default `loss_threshold`: 25, five standard deviations of the score (p about 6e-7 per
/// independent window).
pub const DEFAULT_LOSS_THRESHOLD: f64 = 25.0;
/// Default `boost_loss`: 0.05, the loss prior: a firing loss test reopens a loss only to its
/// prior. A new loss can be anything and 0.3 is its plausible size (the issue's, and the soak's
/// draws), but with 0.3 a day of the soak schedule without any loss ended with an `e_hat` of
/// 1.0 and the loop drifting away (control/README.md, the loss test); kept at the prior until
/// that is understood.
pub const DEFAULT_BOOST_LOSS: f64 = 0.05;

fn default_change_window_fast() -> f64 {
    DEFAULT_CHANGE_WINDOW_FAST
}

fn default_decision_window() -> f64 {
    DEFAULT_DECISION_WINDOW
}

fn default_decision_threshold() -> f64 {
    DEFAULT_DECISION_THRESHOLD
}

fn default_decision_delay() -> f64 {
    DEFAULT_DECISION_DELAY
}

fn default_jump_threshold() -> f64 {
    DEFAULT_JUMP_THRESHOLD
}

fn default_jump_window() -> f64 {
    DEFAULT_JUMP_WINDOW
}

fn default_loss_delay() -> f64 {
    DEFAULT_LOSS_DELAY
}

fn default_loss_window() -> f64 {
    DEFAULT_LOSS_WINDOW
}

fn default_loss_threshold() -> f64 {
    DEFAULT_LOSS_THRESHOLD
}

fn default_boost_loss() -> f64 {
    DEFAULT_BOOST_LOSS
}

/// Default `iterations`: 3. Gauss-Newton on one sample converges in two passes wherever the
/// drag is smooth; the third covers a propeller crossing its kink in the same sample.
pub const DEFAULT_ITERATIONS: u32 = 3;
/// The iterated update stops when no coordinate moved by more than this fraction of its prior
/// standard deviation in the last pass (after the first pass: in the whole update): a step of
/// 1e-4 prior standard deviations (0.5 mN of offset, 0.3 mm/s of wind) cannot move the
/// linearisation of the drag or of a kink enough to matter, so in steady flight one pass is
/// taken and only transients pay for more.
const ITERATION_TOL: f64 = 1e-4;

/// `min_on_probability` is a probability.
const PROBABILITY: Rule = Rule {
    holds: |v| (0.0..=1.0).contains(&v),
    reason: "a probability must lie in [0, 1]",
};
/// `iterations`: the update makes at least one pass.
const ONE_PASS: Rule = Rule {
    holds: |v| v >= 1.0,
    reason: "at least one pass of the update",
};

impl Default for IdentificationSettings {
    fn default() -> Self {
        Self {
            nominal: Params::default(),
            ts: 0.01,
            accel_noise: DEFAULT_ACCEL_NOISE,
            prior_df: DEFAULT_PRIOR_DF,
            prior_e: DEFAULT_PRIOR_E,
            prior_wind: DEFAULT_PRIOR_WIND,
            prior_wind_z: DEFAULT_PRIOR_WIND_Z,
            drift_df: DEFAULT_DRIFT_DF,
            drift_e: DEFAULT_DRIFT_E,
            drift_wind: DEFAULT_DRIFT_WIND,
            change_window: DEFAULT_CHANGE_WINDOW,
            change_window_fast: DEFAULT_CHANGE_WINDOW_FAST,
            change_threshold: DEFAULT_CHANGE_THRESHOLD,
            boost_df: DEFAULT_BOOST_DF,
            boost_e: DEFAULT_BOOST_E,
            escape_sigma: DEFAULT_ESCAPE_SIGMA,
            kink_margin: DEFAULT_KINK_MARGIN,
            iterations: DEFAULT_ITERATIONS,
            min_on_probability: DEFAULT_MIN_ON_PROBABILITY,
            loss_window: DEFAULT_LOSS_WINDOW,
            loss_threshold: DEFAULT_LOSS_THRESHOLD,
            boost_loss: DEFAULT_BOOST_LOSS,
            decision_window: DEFAULT_DECISION_WINDOW,
            decision_threshold: DEFAULT_DECISION_THRESHOLD,
            decision_delay: DEFAULT_DECISION_DELAY,
            jump_threshold: DEFAULT_JUMP_THRESHOLD,
            jump_window: DEFAULT_JUMP_WINDOW,
            loss_delay: DEFAULT_LOSS_DELAY,
            stuck: StuckSettings::default(),
        }
    }
}

impl IdentificationSettings {
    /// Checks every setting, naming the first bad one.
    pub fn validate(&self) -> Result<(), IdentificationError> {
        self.nominal.validate()?;
        check_rules(&[
            ("Ts", self.ts, POSITIVE),
            ("accel_noise", self.accel_noise, POSITIVE),
            ("prior_df", self.prior_df, POSITIVE),
            ("prior_e", self.prior_e, POSITIVE),
            ("prior_wind", self.prior_wind, POSITIVE),
            ("prior_wind_z", self.prior_wind_z, POSITIVE),
            ("change_window", self.change_window, POSITIVE),
            ("change_window_fast", self.change_window_fast, POSITIVE),
            ("change_threshold", self.change_threshold, POSITIVE),
            ("drift_df", self.drift_df, NON_NEGATIVE),
            ("drift_e", self.drift_e, NON_NEGATIVE),
            ("drift_wind", self.drift_wind, NON_NEGATIVE),
            ("boost_df", self.boost_df, NON_NEGATIVE),
            ("boost_e", self.boost_e, NON_NEGATIVE),
            ("escape_sigma", self.escape_sigma, NON_NEGATIVE),
            ("kink_margin", self.kink_margin, NON_NEGATIVE),
            ("min_on_probability", self.min_on_probability, PROBABILITY),
            ("iterations", f64::from(self.iterations), ONE_PASS),
            ("loss_window", self.loss_window, POSITIVE),
            ("loss_threshold", self.loss_threshold, POSITIVE),
            ("boost_loss", self.boost_loss, NON_NEGATIVE),
            ("decision_window", self.decision_window, NON_NEGATIVE),
            ("decision_threshold", self.decision_threshold, NON_NEGATIVE),
            ("decision_delay", self.decision_delay, NON_NEGATIVE),
            ("jump_threshold", self.jump_threshold, NON_NEGATIVE),
            ("jump_window", self.jump_window, NON_NEGATIVE),
            ("loss_delay", self.loss_delay, NON_NEGATIVE),
        ])?;
        if self.change_window < self.ts {
            return Err(IdentificationError::Setting {
                field: "change_window",
                value: self.change_window,
                reason: "the change detector's memory must be at least one sample period",
            });
        }
        self.stuck.validate()
    }

    /// The prior standard deviation of each parameter (also the cap of its posterior), in
    /// the order `df_1..4, e_1..4, wind`; the filter uses the same for `c_i` and `g_i`.
    pub fn prior_std(&self) -> [f64; N_THETA] {
        let mut s = [0.0; N_THETA];
        s[C..C + 4].fill(self.prior_df);
        s[G..G + 4].fill(self.prior_e);
        s[WIND..WIND + 2].fill(self.prior_wind);
        s[WIND + 2] = self.prior_wind_z;
        s
    }

    /// The cap of each posterior standard deviation: the prior's, the losses' raised to
    /// `boost_loss` and `boost_e` (a loss found by the loss test or by the second hypothesis
    /// of a change may be far from the healthy prior).
    pub fn cap_std(&self) -> [f64; N_THETA] {
        let mut s = self.prior_std();
        s[G..G + 4].fill(self.prior_e.max(self.boost_loss).max(self.boost_e));
        s
    }

    /// The measurement noise variances `R_j = (M_j accel_noise)^2`, N^2 and (N m)^2.
    pub fn noise_variance(&self) -> [f64; 4] {
        let mass = self.nominal.mass_diag();
        std::array::from_fn(|j| (mass[j] * self.accel_noise).powi(2))
    }

    /// The weight `beta = min(Ts / change_window, 1)` of a sample in the moving averages of
    /// the change detector and of the escape test.
    fn detector_weight(&self) -> f64 {
        (self.ts / self.change_window).min(1.0)
    }

    /// The weight of a sample in the fast window of the change detector.
    fn fast_detector_weight(&self) -> f64 {
        (self.ts / self.change_window_fast).min(1.0)
    }

    fn drift_variance(&self) -> [f64; N_THETA] {
        let mut q = [0.0; N_THETA];
        q[C..C + 4].fill(self.drift_df.powi(2) * self.ts);
        q[G..G + 4].fill(self.drift_e.powi(2) * self.ts);
        q[WIND..WIND + 3].fill(self.drift_wind.powi(2) * self.ts);
        q
    }

    /// Bounds of the filter's coordinates ([`Gains`]): `|c| <= 10 f_max`, `g` in
    /// [`GAIN_RANGE`], `|wind| <= 50 m/s`: safety nets far outside what a run produces, so that
    /// the state stays finite whatever the data; the filter itself is unconstrained.
    fn bounds(&self) -> [(f64, f64); N_THETA] {
        let df = DF_LIMIT_FACTOR * self.nominal.f_max;
        let mut b = [(0.0, 0.0); N_THETA];
        b[C..C + 4].fill((-df, df));
        b[G..G + 4].fill(GAIN_RANGE);
        b[WIND..WIND + 3].fill((-WIND_LIMIT, WIND_LIMIT));
        b
    }
}

/// Per-group confidence of an [`Estimate`]: posterior standard deviations, each capped at its
/// prior (so an unobservable quantity reports its prior standard deviation, never NaN or
/// infinity), and the stuck detector's evidence.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Confidence {
    /// Standard deviation of each thrust offset estimate, N, in `[0, prior_df]`.
    pub df_std: [f64; 4],
    /// Standard deviation of each efficiency-loss estimate, in `[0, prior_e]`.
    pub e_std: [f64; 4],
    /// Standard deviation of each wind component, m/s, in `[0, prior_wind]`.
    pub wind_std: [f64; 3],
    /// Commanded travel, rad, that the measured angle has not followed since it last moved:
    /// 0 for a servo seen moving, at least `stuck.travel` while flagged.
    pub stuck_evidence: [f64; 4],
}

/// What the identifier reports after a sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Thrust offsets `df_hat_i`, N (the meaning of the controller's `d_hat`).
    pub df_hat: [f64; 4],
    /// Efficiency losses `e_hat_i` in [0, 1].
    pub e_hat: [f64; 4],
    /// Whether each propeller's angle is flagged stuck.
    pub stuck_hat: [bool; 4],
    /// The stuck angle of a flagged propeller, rad: its measured angle (the last measured
    /// angle for a propeller that is not flagged, so the output is always defined).
    pub mu_stuck_hat: [f64; 4],
    /// The wind, inertial frame (z down), m/s.
    pub wind_hat: [f64; 3],
    /// The predicted actual thrust `(1 - e_hat) max(f + df_hat, 0)` of the command held during
    /// the last period, N.
    pub thrust_hat: [f64; 4],
    /// Confidence of each group.
    pub confidence: Confidence,
    /// Whether the change detector fired at this sample (the propeller parameters were
    /// re-opened).
    pub change: bool,
    /// The normalised innovation squared `nu' S^-1 nu` of this sample (chi-square with 4
    /// degrees of freedom, mean 4, when the filter is consistent): a check of the filter, 0
    /// when the sample was not used.
    pub nis: f64,
}

/// Everything an [`Identifier`] remembers between samples, to save and restore it (FMU
/// states); [`IdentificationMemory::validate`] refuses what no run can produce.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IdentificationMemory {
    /// The parameter estimate in the filter's coordinates: offset forces `c_i = (1 - e_i)
    /// df_i`, gains `g_i = 1 - e_i`, wind.
    pub gains: Gains,
    /// Its covariance, row-major, order `c_1..4, g_1..4, wind_x, wind_y, wind_z`.
    pub covariance: [[f64; N_THETA]; N_THETA],
    /// The change detector's moving average of whitened innovations.
    pub change_average: [f64; 4],
    /// The change detector's moving average over its fast window (`change_window_fast`).
    #[serde(default)]
    pub change_average_fast: [f64; 4],
    /// The gains `g_i` averaged over the change detector's two windows (slow, fast): what the
    /// gains were before the window's samples, restored when that window finds a change.
    #[serde(default = "unit_gains")]
    pub gain_reference: [[f64; 4]; 2],
    /// Per propeller, the moving average of the unexplained force along its direction while it
    /// is predicted off, N (the escape test).
    pub escape_average: [f64; 4],
    /// Changes detected so far.
    pub changes: u64,
    /// Decisions for the second hypothesis (losses re-opened) so far.
    #[serde(default)]
    pub adoptions: u64,
    /// Each propeller's loss test ([`loss`]).
    #[serde(default)]
    pub loss: [LossTest; 4],
    /// The stuck detector of each propeller.
    pub stuck: [StuckTracker; 4],
    /// The measured angles of the last update (`None` before the first).
    pub last_mu: Option<[f64; 4]>,
    /// The angle command that was held before the last update's (`None` before the first).
    pub last_mu_command: Option<[f64; 4]>,
    /// The thrust command of the last update, clipped to [0, f_max], N (the offsets are
    /// reported at it, see [`Gains::theta_at`]).
    pub last_f: [f64; 4],
    /// Updates taken.
    pub samples: u64,
    /// The second hypothesis while a decision window is open (see
    /// [`IdentificationSettings::decision_window`]).
    #[serde(default)]
    pub alternative: Option<Box<Alternative>>,
    /// The jump test while armed ([`IdentificationSettings::jump_threshold`]).
    #[serde(default)]
    pub jump: Option<JumpTest>,
    /// `samples` at the last detected change (0 before the first).
    #[serde(default)]
    pub change_sample: u64,
}

/// The jump test: after a thrust command jumped, the whitened innovation with the gains held
/// at their values before the jump, averaged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JumpTest {
    /// The gains before the jump.
    pub gains: [f64; 4],
    /// The moving average (memory `change_window`) of the held-gain whitened innovation.
    pub average: [f64; 4],
    /// Its moving average over `change_window_fast`.
    pub average_fast: [f64; 4],
    /// Samples left before the test disarms.
    pub samples_left: u64,
}

/// The second hypothesis after a detected change: the filter with the losses re-opened too,
/// followed beside the reported one until the decision.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Alternative {
    /// Its filter memory (without an alternative of its own).
    pub memory: IdentificationMemory,
    /// The sum over the window of the reported filter's negative log-likelihood of each
    /// sample's innovation minus this one's.
    pub advantage: f64,
    /// Samples followed since the change.
    pub samples: u64,
}

/// The gain references of a fresh identifier (and of a memory saved before they existed):
/// healthy propellers, `g = 1`.
fn unit_gains() -> [[f64; 4]; 2] {
    [[1.0; 4]; 2]
}

/// Relative tolerance of the symmetry and positive-semi-definiteness checks of a restored
/// covariance: far above the rounding of the filter's own updates (it symmetrises every
/// sample, leaving asymmetries of order 1e-16 of the largest entry) and far below any real
/// asymmetry.
const MEMORY_TOL: f64 = 1e-9;

impl IdentificationMemory {
    /// The memory of a fresh identifier: the prior (healthy propellers, `c = 0`, `g = 1`, no
    /// wind; covariance `diag(prior_std)^2`).
    pub fn prior(settings: &IdentificationSettings) -> Self {
        let s = settings.prior_std();
        let mut covariance = [[0.0; N_THETA]; N_THETA];
        for k in 0..N_THETA {
            covariance[k][k] = s[k] * s[k];
        }
        Self {
            gains: Gains {
                g: [1.0; 4],
                ..Gains::default()
            },
            covariance,
            change_average: [0.0; 4],
            change_average_fast: [0.0; 4],
            gain_reference: unit_gains(),
            escape_average: [0.0; 4],
            changes: 0,
            loss: [LossTest::default(); 4],
            stuck: [StuckTracker::default(); 4],
            last_mu: None,
            last_mu_command: None,
            last_f: [0.0; 4],
            samples: 0,
            adoptions: 0,
            alternative: None,
            jump: None,
            change_sample: 0,
        }
    }

    /// Refuses a memory with a non-finite number, an estimate outside its bounds (the gain
    /// `g = 1 - e` in [`GAIN_RANGE`], `|c| <= 10 f_max`, `|wind| <= 50 m/s`, the last thrust
    /// command in [0, f_max]), a covariance that is not symmetric,
    /// not positive semi-definite or above the prior cap, an angle outside (-pi, pi] or a
    /// negative evidence; the error names the field (1-based indices). The checks run in a
    /// fixed order (the estimate, its covariance, the detectors, the last commands) and the
    /// error names the first refusal.
    pub fn validate(&self, settings: &IdentificationSettings) -> Result<(), IdentificationError> {
        self.check_gains(settings)?;
        check_covariance(&self.covariance, &settings.cap_std())?;
        self.check_detectors()?;
        self.check_commands(settings.nominal.f_max)?;
        if let Some(alt) = &self.alternative {
            refuse_if(
                alt.memory.alternative.is_some(),
                || "alternative.alternative".to_string(),
                1.0,
                "the second hypothesis has none of its own",
            )?;
            refuse_if(
                !alt.advantage.is_finite(),
                || "alternative.advantage".to_string(),
                alt.advantage,
                "must be finite",
            )?;
            alt.memory.validate(settings).map_err(|e| match e {
                IdentificationError::Memory {
                    field,
                    value,
                    reason,
                } => IdentificationError::Memory {
                    field: format!("alternative.{field}"),
                    value,
                    reason,
                },
                other => other,
            })?;
        }
        Ok(())
    }

    /// Every filter coordinate finite and within its safety bounds.
    fn check_gains(&self, settings: &IdentificationSettings) -> Result<(), IdentificationError> {
        let x = self.gains.to_array();
        for (k, (&v, (lo, hi))) in x.iter().zip(settings.bounds()).enumerate() {
            let field = || format!("gains.{}", GAIN_NAMES[k]);
            refuse_if(!v.is_finite(), field, v, "must be finite")?;
            refuse_if(
                v < lo || v > hi,
                field,
                v,
                "outside its range (g = 1 - e in [-0.5, 1.5], |c| <= 10 f_max, |wind| <= 50 m/s)",
            )?;
        }
        Ok(())
    }

    /// The averages of the change detector and of the escape test finite, each stuck tracker
    /// at a finite angle in (-pi, pi] with a finite, non-negative evidence.
    fn check_detectors(&self) -> Result<(), IdentificationError> {
        refuse_non_finite("change_average", &self.change_average)?;
        refuse_non_finite("change_average_fast", &self.change_average_fast)?;
        for (w, reference) in self.gain_reference.iter().enumerate() {
            for (i, &g) in reference.iter().enumerate() {
                refuse_if(
                    !g.is_finite() || !(GAIN_RANGE.0..=GAIN_RANGE.1).contains(&g),
                    || format!("gain_reference[{}][{}]", w + 1, i + 1),
                    g,
                    "must be a gain in [-0.5, 1.5]",
                )?;
            }
        }
        refuse_non_finite("escape_average", &self.escape_average)?;
        refuse_if(
            self.change_sample > self.samples,
            || "change_sample".to_string(),
            self.change_sample as f64,
            "a change cannot come after the samples taken",
        )?;
        if let Some(jump) = &self.jump {
            refuse_non_finite("jump.average", &jump.average)?;
            refuse_non_finite("jump.average_fast", &jump.average_fast)?;
            for (i, &g) in jump.gains.iter().enumerate() {
                refuse_if(
                    !g.is_finite() || !(GAIN_RANGE.0..=GAIN_RANGE.1).contains(&g),
                    || format!("jump.gains[{}]", i + 1),
                    g,
                    "must be a gain in [-0.5, 1.5]",
                )?;
            }
        }
        for (i, t) in self.loss.iter().enumerate() {
            refuse_broken(
                NON_NEGATIVE,
                || format!("loss[{}].variance", i + 1),
                t.variance,
            )?;
            refuse_non_finite(
                &format!("loss[{}].score_and_mean", i + 1),
                &[t.score, t.mean_f],
            )?;
        }
        for (i, t) in self.stuck.iter().enumerate() {
            refuse_if(
                !t.angle.is_finite()
                    || t.angle <= -std::f64::consts::PI
                    || t.angle > std::f64::consts::PI,
                || format!("stuck[{}].angle", i + 1),
                t.angle,
                "must be a finite angle in (-pi, pi]",
            )?;
            refuse_broken(
                NON_NEGATIVE,
                || format!("stuck[{}].unfollowed", i + 1),
                t.unfollowed,
            )?;
        }
        Ok(())
    }

    /// The last thrust command a thrust in [0, f_max], the last angles finite.
    fn check_commands(&self, f_max: f64) -> Result<(), IdentificationError> {
        for (i, &f) in self.last_f.iter().enumerate() {
            refuse_if(
                !f.is_finite() || !(0.0..=f_max).contains(&f),
                || format!("last_f[{}]", i + 1),
                f,
                "must be a thrust in [0, f_max]",
            )?;
        }
        for (name, angles) in [
            ("last_mu", &self.last_mu),
            ("last_mu_command", &self.last_mu_command),
        ] {
            if let Some(a) = angles {
                refuse_non_finite(name, a)?;
            }
        }
        Ok(())
    }
}

/// Refuses a memory field (named by `field`, called only on refusal) if `bad`.
fn refuse_if(
    bad: bool,
    field: impl FnOnce() -> String,
    value: f64,
    reason: &'static str,
) -> Result<(), IdentificationError> {
    if bad {
        Err(IdentificationError::Memory {
            field: field(),
            value,
            reason,
        })
    } else {
        Ok(())
    }
}

/// Refuses a memory field (as [`refuse_if`]) whose value breaks `rule`, giving its reason.
fn refuse_broken(
    rule: Rule,
    field: impl FnOnce() -> String,
    value: f64,
) -> Result<(), IdentificationError> {
    refuse_if(!(rule.holds)(value), field, value, rule.reason)
}

/// Refuses the first non-finite entry of the memory array `name` (`name[i]`, 1-based).
fn refuse_non_finite(name: &str, values: &[f64]) -> Result<(), IdentificationError> {
    for (i, &x) in values.iter().enumerate() {
        refuse_if(
            !x.is_finite(),
            || format!("{name}[{}]", i + 1),
            x,
            "must be finite",
        )?;
    }
    Ok(())
}

/// A restored covariance: finite, its variances in `[0, prior^2]`, symmetric and positive
/// semi-definite (both to [`MEMORY_TOL`] of its largest entry).
fn check_covariance(
    p: &[[f64; N_THETA]; N_THETA],
    prior: &[f64; N_THETA],
) -> Result<(), IdentificationError> {
    let entry = |r: usize, c: usize| move || format!("covariance[{}][{}]", r + 1, c + 1);
    let mut scale: f64 = 0.0;
    for (r, row) in p.iter().enumerate() {
        for (c, &x) in row.iter().enumerate() {
            refuse_if(!x.is_finite(), entry(r, c), x, "must be finite")?;
            scale = scale.max(x.abs());
        }
    }
    for k in 0..N_THETA {
        let d = p[k][k];
        refuse_if(d < 0.0, entry(k, k), d, "a variance must be non-negative")?;
        refuse_if(
            d > prior[k] * prior[k] * (1.0 + MEMORY_TOL),
            entry(k, k),
            d,
            "a variance may not exceed its prior (prior_std^2)",
        )?;
    }
    for (r, row) in p.iter().enumerate() {
        for (c, &x) in row.iter().enumerate().take(r) {
            refuse_if(
                (x - p[c][r]).abs() > MEMORY_TOL * scale.max(f64::MIN_POSITIVE),
                entry(r, c),
                x,
                "the covariance must be symmetric",
            )?;
        }
    }
    let min = nalgebra::SymmetricEigen::new(Cov::from_fn(|r, c| p[r][c]))
        .eigenvalues
        .min();
    refuse_if(
        min < -MEMORY_TOL * scale,
        || "covariance".to_string(),
        min,
        "the covariance must be positive semi-definite (this is its smallest eigenvalue)",
    )
}

/// One sample's model at an iterate, as the update uses it ([`Identifier`]'s `model_at`).
struct SampleModel {
    /// `d h / d x`, 4 x 11.
    jacobian: SMatrix<f64, 4, N_THETA>,
    /// `z - h(x)`.
    innovation: [f64; 4],
    /// The thrust commands, clipped, N.
    thrust_command: [f64; 4],
    /// The kink's extra noise along the thrust directions.
    kink: SMatrix<f64, 4, 4>,
    /// The escape test's moving averages after this sample.
    escape_average: [f64; 4],
}

/// The names of the filter's coordinates, 1-based, for errors.
const GAIN_NAMES: [&str; N_THETA] = [
    "c[1]", "c[2]", "c[3]", "c[4]", "g[1]", "g[2]", "g[3]", "g[4]", "wind_x", "wind_y", "wind_z",
];

/// The fault identifier: the parameter filter and the stuck detector with their states.
#[derive(Clone, Debug)]
pub struct Identifier {
    settings: IdentificationSettings,
    /// Everything remembered between samples: what [`Identifier::memory`] saves and
    /// [`Identifier::restore_memory`] loads, so both are the same state by construction.
    memory: IdentificationMemory,
    /// The predicted actual thrusts of the last update (reported, not remembered).
    last_thrust: [f64; 4],
    /// Whether the change detector fired at the last update.
    last_change: bool,
    /// The normalised innovation squared of the last update.
    last_nis: f64,
}

impl Identifier {
    /// An identifier at its prior; refuses invalid settings.
    pub fn new(settings: IdentificationSettings) -> Result<Self, IdentificationError> {
        settings.validate()?;
        Ok(Self {
            memory: IdentificationMemory::prior(&settings),
            settings,
            last_thrust: [0.0; 4],
            last_change: false,
            last_nis: 0.0,
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &IdentificationSettings {
        &self.settings
    }

    /// The parameter estimate, the offsets reported at the last thrust command
    /// ([`Gains::theta_at`]).
    pub fn theta(&self) -> Theta {
        self.gains().theta_at(&self.memory.last_f)
    }

    /// The parameter estimate in the filter's coordinates.
    pub fn gains(&self) -> Gains {
        self.memory.gains
    }

    /// The covariance of [`Identifier::theta`] (`df_1..4, e_1..4, wind`), row-major: the
    /// filter's covariance mapped to first order through `df = c / g`, `e = 1 - g` (with `g`
    /// floored at `G_MIN`).
    pub fn theta_covariance(&self) -> [[f64; N_THETA]; N_THETA] {
        let x = self.gains();
        let theta = x.theta();
        // d theta / d (c, g, wind): df_i = c_i / g_i, e_i = 1 - g_i.
        let mut j = Cov::identity();
        for i in 0..N_PROPELLERS {
            let g = x.g[i].max(G_MIN);
            j[(C + i, C + i)] = 1.0 / g;
            j[(C + i, G + i)] = -theta.df[i] / g;
            j[(G + i, G + i)] = -1.0;
        }
        let out = j * self.p() * j.transpose();
        std::array::from_fn(|r| std::array::from_fn(|c| out[(r, c)]))
    }

    /// The filter's covariance of [`Identifier::gains`] (`c_1..4, g_1..4, wind`), row-major.
    pub fn covariance(&self) -> [[f64; N_THETA]; N_THETA] {
        self.memory.covariance
    }

    /// The filter's covariance as a matrix (nalgebra reads an array of arrays as columns, so
    /// the row-major array gives `P'`, and one transpose copies it; [`Identifier::commit`]
    /// stores it back the same way).
    fn p(&self) -> Cov {
        Cov::from(self.memory.covariance).transpose()
    }

    /// Back to the prior.
    pub fn reset(&mut self) {
        self.memory = IdentificationMemory::prior(&self.settings);
        self.last_thrust = [0.0; 4];
        self.last_change = false;
    }

    /// What the identifier remembers.
    pub fn memory(&self) -> IdentificationMemory {
        self.memory.clone()
    }

    /// Restores a memory (validated first; on refusal nothing changes).
    pub fn restore_memory(
        &mut self,
        memory: &IdentificationMemory,
    ) -> Result<(), IdentificationError> {
        memory.validate(&self.settings)?;
        self.memory = memory.clone();
        Ok(())
    }

    /// The current estimate (the one the last [`Identifier::update`] returned).
    ///
    /// Standard deviations: `e = 1 - g` has that of `g`; `df = c / g` that of the first-order
    /// propagation `(P_cc - 2 df P_cg + df^2 P_gg) / g^2` (with `g` floored at `G_MIN`); each
    /// capped at its prior.
    pub fn estimate(&self) -> Estimate {
        let x = self.gains();
        let theta = x.theta_at(&self.memory.last_f);
        let prior = self.settings.cap_std();
        let capped = |v: f64, cap: f64| {
            if v.is_finite() {
                v.max(0.0).sqrt().min(cap)
            } else {
                cap
            }
        };
        let p = &self.memory.covariance;
        let df_std = std::array::from_fn(|i| {
            let g = x.g[i].max(G_MIN);
            let d = theta.df[i];
            let v =
                (p[C + i][C + i] - 2.0 * d * p[C + i][G + i] + d * d * p[G + i][G + i]) / (g * g);
            capped(v, prior[C + i])
        });
        Estimate {
            df_hat: theta.df,
            e_hat: theta.e,
            stuck_hat: std::array::from_fn(|i| self.memory.stuck[i].stuck),
            mu_stuck_hat: std::array::from_fn(|i| self.memory.stuck[i].angle),
            wind_hat: theta.wind,
            thrust_hat: self.last_thrust,
            confidence: Confidence {
                df_std,
                e_std: std::array::from_fn(|i| capped(p[G + i][G + i], prior[G + i])),
                wind_std: std::array::from_fn(|k| capped(p[WIND + k][WIND + k], prior[WIND + k])),
                stuck_evidence: std::array::from_fn(|i| self.memory.stuck[i].unfollowed),
            },
            change: self.last_change,
            nis: self.last_nis,
        }
    }

    /// One sample: the state, body accelerations and propeller angles measured now, and the
    /// command held during the last period (the one that produced these accelerations).
    /// Refuses non-finite inputs without changing any state.
    ///
    /// Should the filter's arithmetic overflow on absurd but finite inputs, the parameter
    /// update of that sample is skipped (the estimate is kept) and the stuck detector still
    /// runs.
    pub fn update(
        &mut self,
        measurement: &Measurement,
        last_command: &Command,
    ) -> Result<Estimate, IdentificationError> {
        check_finite("eta", &measurement.state.eta)?;
        check_finite("nu", &measurement.state.nu)?;
        check_finite("nu_dot", &measurement.nu_dot)?;
        check_finite("mu", &measurement.mu)?;
        check_finite("f_cmd", &last_command.f)?;
        check_finite("mu_cmd", &last_command.mu)?;
        self.update_stuck(&measurement.mu, &last_command.mu);
        self.last_change = false;
        self.last_nis = 0.0;
        self.filter(measurement, last_command);
        self.memory.samples += 1;
        Ok(self.estimate())
    }

    fn update_stuck(&mut self, mu: &[f64; 4], mu_command: &[f64; 4]) {
        let mu: [f64; 4] = std::array::from_fn(|i| plant::wrap_angle(mu[i]));
        let command: [f64; 4] = std::array::from_fn(|i| plant::wrap_angle(mu_command[i]));
        let memory = &mut self.memory;
        for i in 0..N_PROPELLERS {
            match memory.last_mu {
                Some(last) => {
                    let dm = plant::wrap_angle(mu[i] - last[i]);
                    let dc = memory
                        .last_mu_command
                        .map(|c| plant::wrap_angle(command[i] - c[i]));
                    memory.stuck[i].update(&self.settings.stuck, mu[i], dm, dc);
                }
                None => memory.stuck[i].angle = mu[i],
            }
        }
        memory.last_mu = Some(mu);
        memory.last_mu_command = Some(command);
    }

    /// The measurement model at the iterate `x` with the kink: the Jacobian, the innovation
    /// `z - h(x)`, the clipped thrust commands, the kink's extra noise and the escape averages.
    ///
    /// With the propeller's linear thrust `u = g f + c ~ N(mu, s^2)` (`s^2` from the
    /// covariance) and `Phi = P(u > 0)`:
    ///
    /// - likely enough on (`Phi >= min_on_probability` and `Phi > 0`): statistical
    ///   linearisation of the kink, the thrust `max(u, 0)` predicted by its mean, the slope
    ///   `Phi` in the Jacobian, and the variance the slope does not explain counted as noise
    ///   along `b_i` ([`rectified`]); far on this is the linear model;
    /// - otherwise: the mean again, but the propeller's own parameters learn nothing and its
    ///   whole thrust variance is noise. A sample there says only that `u <= 0`, a one-sided
    ///   statement that a Gaussian filter would turn into false confidence if it were repeated
    ///   at every sample: the offset is only bounded;
    /// - escape: such a propeller learns `c` after all (linear model, its thrust negative at
    ///   `x`, so the filter can bring it back) when the moving average of the unexplained force
    ///   along its direction exceeds `escape_sigma` of its standard deviation, in either
    ///   direction: its force persistently disagrees with the prediction ([`Kink::escape`]);
    /// - the gain learns only while `u > kink_margin`: near the kink a propeller that crosses
    ///   `f + df = 0` looks to a linear fit like a reduced gain.
    fn model_at(
        &self,
        m: &Measurement,
        command: &Command,
        x: &Vec11,
        p: &Cov,
        r: &[f64; 4],
    ) -> SampleModel {
        let s = &self.settings;
        let x = Gains::from_array(&(*x).into());
        let lin = linearise_gains(&s.nominal, &m.state, &m.nu_dot, command, &m.mu, &x);
        let mut jacobian = lin.jacobian;
        average_wind_slope(&mut jacobian, &s.nominal, m, &x.wind, p);
        let mut kink = Kink::at(&lin, &x, p, s.min_on_probability);
        let mut innovation = kink.innovation(&lin);
        let escape_average = kink.escape(&lin, &mut innovation, &self.memory.escape_average, s, r);
        SampleModel {
            jacobian: kink.propeller_columns(&lin, jacobian, s.kink_margin),
            innovation,
            thrust_command: lin.f,
            kink: kink.noise(&lin),
            escape_average,
        }
    }

    /// The extended Kalman filter step: drift, cap, iterated update with the kink, bounds,
    /// change detection, loss tests.
    ///
    /// The change detector tests the innovation of the sample at the prediction; when it
    /// fires, the prediction's propeller variances are re-opened and the sample is processed
    /// again from them, so that the sample which shows a step already updates under the
    /// hypothesis of a step. Updated first and re-opened after, as before, the step's first
    /// samples went into whatever the covariance favoured: at a high command that is the gain
    /// (its thrust uncertainty `sigma_g f` grows with `f`), a false loss at every offset step.
    fn filter(&mut self, m: &Measurement, command: &Command) {
        // The second hypothesis follows the sample first; the reported filter's transient
        // outputs (NIS, change flag, predicted thrusts) are the ones kept.
        let alternative = self.memory.alternative.take().map(|mut alt| {
            std::mem::swap(&mut self.memory, &mut alt.memory);
            let (nll, _) = self.filter_one(m, command, false, false);
            std::mem::swap(&mut self.memory, &mut alt.memory);
            (alt, nll)
        });
        self.last_change = false;
        self.last_nis = 0.0;
        let (nll, fork) = self.filter_one(m, command, true, alternative.is_none());
        let new_alternative = |memory| {
            Box::new(Alternative {
                memory,
                advantage: 0.0,
                samples: 0,
            })
        };
        let Some((mut alt, alt_nll)) = alternative else {
            self.memory.alternative = fork.map(new_alternative);
            return;
        };
        let s = &self.settings;
        if let (Some(a), Some(b)) = (nll, alt_nll) {
            if alt.samples as f64 * s.ts >= s.decision_delay {
                alt.advantage += a - b;
            }
        }
        alt.samples += 1;
        let due = alt.samples as f64 * s.ts >= s.decision_window;
        if 2.0 * alt.advantage > s.decision_threshold {
            // A sequential decision: as soon as the data favour the second hypothesis enough.
            // It saw this sample's change (if any) itself.
            self.adopt(*alt);
        } else if fork.is_none() && !due {
            self.memory.alternative = Some(alt);
        } else {
            self.memory.alternative = fork.map(new_alternative);
        }
    }

    /// One filter's step on the current memory: drift, cap, iterated update with the kink,
    /// bounds, change detection, loss tests. Returns the sample's negative log-likelihood at
    /// the prediction and, for the reported filter (`main`) at a detected change with a
    /// decision window, the memory of the second hypothesis (the same sample with the losses
    /// re-opened too).
    ///
    /// The change detector tests the innovation of the sample at the prediction; when it
    /// fires, the prediction's propeller variances are re-opened and the sample is processed
    /// again from them, so that the sample which shows a step already updates under the
    /// hypothesis of a step. Updated first and re-opened after, as before, the step's first
    /// samples went into whatever the covariance favoured: at a high command that is the gain
    /// (its thrust uncertainty `sigma_g f` grows with `f`), a false loss at every offset step.
    fn filter_one(
        &mut self,
        m: &Measurement,
        command: &Command,
        main: bool,
        settled: bool,
    ) -> (Option<f64>, Option<IdentificationMemory>) {
        let prior = self.settings.cap_std();
        let mut prediction = self.predict(m, command, &prior);
        let Some(mut posterior) = self.iterated_update(&prediction, &prior) else {
            return (None, None);
        };
        let nll = posterior.nll;
        self.last_nis = posterior.whitened.norm_squared();
        let (mut averages, window, mut fired) =
            self.detect_change(&posterior.whitened, &posterior.f);
        let jumped = if main && settled {
            self.test_jump(&prediction, &posterior, fired)
        } else {
            self.memory.jump = None;
            None
        };
        if let Some(gains) = jumped {
            // `test_jump` never fires in a sample where the change detector did.
            averages = ([0.0; 4], [0.0; 4]);
            self.declare_change(&posterior.f);
            fired = true;
            for (i, g) in gains.iter().enumerate() {
                prediction.x[G + i] = *g;
            }
        }
        let mut fork = None;
        if fired {
            if let (Some(w), None) = (window, jumped) {
                for i in 0..N_PROPELLERS {
                    prediction.x[G + i] = self.memory.gain_reference[w][i];
                }
            }
            let split = main && self.settings.decision_window > 0.0;
            if split {
                let mut both = prediction.clone();
                self.reopen(&mut both.p, &posterior.f, true, &prior);
                if let Some(b) = self.iterated_update(&both, &prior) {
                    let mut memory = self.memory.clone();
                    std::mem::swap(&mut self.memory, &mut memory);
                    self.finish(&b, averages, &prior, false);
                    std::mem::swap(&mut self.memory, &mut memory);
                    fork = Some(memory);
                }
            }
            self.reopen(&mut prediction.p, &posterior.f, !split, &prior);
            if let Some(again) = self.iterated_update(&prediction, &prior) {
                posterior = again;
            }
        }
        self.finish(&posterior, averages, &prior, main);
        (Some(nll), fork)
    }

    /// The jump test of the reported filter: armed (or re-armed) when a clipped thrust
    /// command moved by more than `jump_threshold` since the last sample, with the gains of
    /// the prediction; while armed, the sample's whitened innovation with the gains held
    /// there, `w - sum_i f_i (g_jump_i - g_i) L^-1 Phi_i b_i`, is averaged over the change
    /// detector's two windows and tested like them. Returns the held gains when it fires (and
    /// disarms); disarms, returning `None`, when the change detector fired.
    fn test_jump(
        &mut self,
        prediction: &Prediction,
        posterior: &Posterior,
        fired: bool,
    ) -> Option<[f64; 4]> {
        let s = &self.settings;
        if s.jump_threshold <= 0.0 || fired {
            self.memory.jump = None;
            return None;
        }
        let f_max = s.nominal.f_max;
        let jumped = self.memory.samples > 0
            && (0..N_PROPELLERS).any(|i| {
                (prediction.command.f[i].clamp(0.0, f_max) - self.memory.last_f[i]).abs()
                    > s.jump_threshold
            });
        let window = (s.jump_window / s.ts).round() as u64;
        let pred_g: [f64; 4] = std::array::from_fn(|i| prediction.x[G + i]);
        let mut jump = match (self.memory.jump.take(), jumped) {
            (Some(mut j), true) => {
                j.samples_left = window;
                j
            }
            (Some(j), false) => j,
            (None, true) => JumpTest {
                gains: pred_g,
                average: [0.0; 4],
                average_fast: [0.0; 4],
                samples_left: window,
            },
            (None, false) => return None,
        };
        let mut w = posterior.whitened;
        for (i, (u, _)) in posterior.thrust_columns.iter().enumerate() {
            w -= u * (posterior.f[i] * (jump.gains[i] - pred_g[i]));
        }
        if jumped {
            // A loss test whose window holds the jump takes its step for a slope.
            self.memory.loss = posterior.f.map(LossTest::restart);
        }
        for (avg, beta) in [
            (&mut jump.average, s.detector_weight()),
            (&mut jump.average_fast, s.fast_detector_weight()),
        ] {
            let chi2 = average_chi2(avg, &w, beta);
            if chi2.is_finite() && chi2 > s.change_threshold {
                return Some(jump.gains);
            }
            if !avg.iter().all(|a| a.is_finite()) {
                return None;
            }
        }
        jump.samples_left = jump.samples_left.saturating_sub(1);
        if jump.samples_left > 0 {
            self.memory.jump = Some(jump);
        }
        None
    }

    /// The loss tests (of the reported filter only) and the commit of a posterior.
    fn finish(
        &mut self,
        posterior: &Posterior,
        averages: ([f64; 4], [f64; 4]),
        prior: &[f64; N_THETA],
        reported: bool,
    ) {
        let mut p = posterior.p;
        if reported {
            self.test_losses(posterior, &mut p, prior);
        } else {
            // The second hypothesis has its losses re-opened already: it runs no loss tests.
            self.memory.loss = posterior.f.map(LossTest::restart);
        }
        self.commit(
            &posterior.x,
            &p,
            posterior.f,
            averages,
            posterior.escape_average,
        );
    }

    /// Re-opens the propeller parameters of `p` at a detected change: each offset's standard
    /// deviation raised to at least `boost_df`, and with `gains` the gain of each propeller
    /// commanded above `kink_margin` to `boost_e` along the direction that keeps the thrust at
    /// this sample's command `f` (`dc = -f dg`, so the step itself is the offset's to explain); adding a non-negative diagonal or `k v v'`
    /// keeps P positive semi-definite. Capped at the prior.
    fn reopen(&self, p: &mut Cov, f: &[f64; 4], gains: bool, prior: &[f64; N_THETA]) {
        let s = &self.settings;
        for (i, &f) in f.iter().enumerate() {
            let (c, g) = (C + i, G + i);
            p[(c, c)] += (s.boost_df * s.boost_df - p[(c, c)]).max(0.0);
            // Not below the kink margin: there the gain learns nothing anyway (a propeller on
            // its kink, whose offset stepped, only gave the second hypothesis a transient to
            // absorb: a false decision at a soak's fault-set step).
            if gains && f > s.kink_margin {
                let k = (s.boost_e * s.boost_e - p[(g, g)]).max(0.0);
                let v = [(c, -f), (g, 1.0)];
                for (a, va) in v {
                    for (b, vb) in v {
                        p[(a, b)] += k * va * vb;
                    }
                }
            }
        }
        cap_covariance(p, prior);
    }

    /// Takes the second hypothesis for the reported one (the stuck detectors, the angle
    /// history and the counters stay the reported filter's: the second hypothesis does not
    /// follow them).
    fn adopt(&mut self, alt: Alternative) {
        let mut b = alt.memory;
        b.stuck = self.memory.stuck;
        b.last_mu = self.memory.last_mu;
        b.last_mu_command = self.memory.last_mu_command;
        b.samples = self.memory.samples;
        b.changes = self.memory.changes;
        b.change_sample = self.memory.change_sample;
        b.alternative = None;
        // A loss the second hypothesis re-opened but that its data do not set apart from the
        // reported one (within `UNMEASURED_LOSS` of its standard deviation: a propeller at a
        // low command, whose thrust hardly depends on its gain), or of a propeller now below
        // the kink margin (where a gain learns nothing, so what moved it was the kink's
        // curvature through its correlation with the offset), is the reported filter's
        // again: its gain and variance, uncorrelated, the offset moved to keep the thrust at
        // the command. Else it would wander within the re-opened width.
        for i in 0..N_PROPELLERS {
            let g = G + i;
            let (g_rep, var_rep) = (self.memory.gains.g[i], self.memory.covariance[g][g]);
            let apart = (b.gains.g[i] - g_rep).abs() >= UNMEASURED_LOSS * b.covariance[g][g].sqrt();
            let learns = b.gains.g[i] * b.last_f[i] + b.gains.c[i] > self.settings.kink_margin;
            if apart && learns {
                continue;
            }
            b.gains.c[i] += (b.gains.g[i] - g_rep) * b.last_f[i];
            b.gains.g[i] = g_rep;
            for k in 0..N_THETA {
                b.covariance[g][k] = 0.0;
                b.covariance[k][g] = 0.0;
            }
            b.covariance[g][g] = var_rep;
        }
        self.memory = b;
        self.memory.adoptions += 1;
        self.last_thrust = self.predicted_thrust();
    }

    /// The prediction of one period: the parameters are random walks, so the mean stays and
    /// the covariance grows by the drift, capped at the prior; with what every pass of the
    /// update shares (the noise, the bounds, the drag's curvature at the predicted wind).
    fn predict<'a>(
        &self,
        m: &'a Measurement,
        command: &'a Command,
        prior: &[f64; N_THETA],
    ) -> Prediction<'a> {
        let s = &self.settings;
        let q = s.drift_variance();
        let mut p = self.p();
        for k in 0..N_THETA {
            p[(k, k)] += q[k];
        }
        cap_covariance(&mut p, prior);
        Prediction {
            m,
            command,
            x: Vec11::from(self.memory.gains.to_array()),
            curvature: drag_curvature(s, m, &self.memory.gains.wind, &p),
            p,
            r: s.noise_variance(),
            bounds: s.bounds(),
        }
    }

    /// Iterated update (Gauss-Newton on this sample's posterior): relinearise the drag and
    /// the kink at each iterate x_i, x_{i+1} = x_pred + K_i (z - h(x_i) - H_i (x_pred - x_i)),
    /// at most `iterations` passes, stopping when a pass moves no coordinate by more than
    /// [`ITERATION_TOL`] of its prior standard deviation. The posterior is that of the last
    /// finite pass; the whitened innovation and the escape averages are the first pass's (at
    /// the prediction). `None` when no pass gave a finite posterior.
    fn iterated_update(
        &self,
        prediction: &Prediction,
        prior: &[f64; N_THETA],
    ) -> Option<Posterior> {
        let mut first = None;
        let mut accepted = None;
        let mut x_i = prediction.x;
        for _ in 0..self.settings.iterations.max(1) {
            let Some(pass) = self.pass(prediction, &x_i) else {
                break;
            };
            first.get_or_insert_with(|| {
                let log_det: f64 = pass.chol.l().diagonal().iter().map(|d| 2.0 * d.ln()).sum();
                let whitened = pass.whitened();
                let nll = 0.5 * (whitened.norm_squared() + log_det);
                ((whitened, pass.escape_average, pass.thrust_columns()), nll)
            });
            if !pass.x.iter().all(|v| v.is_finite()) || !pass.p.iter().all(|v| v.is_finite()) {
                break;
            }
            let step = (0..N_THETA)
                .map(|k| ((pass.x[k] - x_i[k]) / prior[k]).abs())
                .fold(0.0, f64::max);
            x_i = pass.x;
            accepted = Some((pass.x, pass.p, pass.f));
            if step < ITERATION_TOL {
                break;
            }
        }
        let (((whitened, escape_average, thrust_columns), nll), (x, p, f)) = (first?, accepted?);
        Some(Posterior {
            x,
            p,
            f,
            whitened,
            escape_average,
            thrust_columns,
            nll,
        })
    }

    /// One pass of the update with the model linearised at the iterate `x_i`: the Kalman gain
    /// `K = P H' S^-1` applied to the prediction, the mean clamped to its bounds, the
    /// covariance symmetrised with its diagonal kept non-negative. `None` when `S` is not
    /// positive definite.
    fn pass(&self, prediction: &Prediction, x_i: &Vec11) -> Option<Pass> {
        let Prediction {
            m,
            command,
            x: x_pred,
            p,
            r,
            ..
        } = prediction;
        let SampleModel {
            jacobian: h,
            innovation,
            thrust_command: f,
            kink,
            escape_average,
        } = self.model_at(m, command, x_i, p, r);
        let nu = nalgebra::Vector4::from(innovation) + h * (x_i - x_pred);
        let pht = p * h.transpose();
        let mut sm = h * pht + prediction.curvature + kink;
        for j in 0..4 {
            sm[(j, j)] += r[j];
        }
        let chol = sm.cholesky()?;
        // K = P H' S^-1, from S K' = H P.
        let gain = chol.solve(&pht.transpose()).transpose();
        let mut x = x_pred + gain * nu;
        let mut p_new = p - gain * pht.transpose();
        p_new = (p_new + p_new.transpose()) * 0.5;
        clamp_to_bounds(&mut x, &prediction.bounds);
        for k in 0..N_THETA {
            p_new[(k, k)] = p_new[(k, k)].max(0.0);
        }
        Some(Pass {
            nu,
            chol,
            escape_average,
            x,
            p: p_new,
            f,
            h,
        })
    }

    /// The change detector: the whitened innovation `L^-1 nu` (`S = L L'`) of the sample at
    /// the prediction, alone and in moving averages over `change_window_fast` and
    /// `change_window`, each tested as chi-square with 4 degrees of freedom (an average `a` of
    /// weight `beta` has the statistic `|a|^2 (2 - beta) / beta`) against `change_threshold`.
    /// When one fires, the averages and the loss tests start again (a loss test's window holds
    /// the step's innovations) and `last_change` is set; the caller re-opens the propeller
    /// parameters ([`Self::reopen`]). Returns the new (slow, fast) averages, the longest window
    /// that fired (0 slow, 1 fast; `None` for the single sample or no change), whose gain
    /// reference the caller restores, and whether a change was detected.
    ///
    /// Why restore: until a window fires, its samples updated the filter as if nothing had
    /// changed, and at a nearly constant command a thrust step can only be split between the
    /// offset and the gain by the covariance (observability point 2), which at a high command
    /// gives most of it to the gain. The change detector's hypothesis is a step of the offsets;
    /// the gains' movement during the window is then an artefact of the step, and the gain
    /// references (moving averages of `g` over the same windows) are what they were before it.
    /// A loss is learnt from the slope afterwards (and a new one is found by the loss test).
    fn detect_change(
        &mut self,
        whitened: &nalgebra::Vector4<f64>,
        f: &[f64; 4],
    ) -> (([f64; 4], [f64; 4]), Option<usize>, bool) {
        let s = &self.settings;
        let mut fired = whitened.norm_squared() > s.change_threshold;
        let mut window = None;
        let mut averages = [self.memory.change_average, self.memory.change_average_fast];
        for (w, (avg, beta)) in averages
            .iter_mut()
            .zip([s.detector_weight(), s.fast_detector_weight()])
            .enumerate()
        {
            let chi2 = average_chi2(avg, whitened, beta);
            if chi2.is_finite() && chi2 > s.change_threshold {
                fired = true;
                window.get_or_insert(w);
            }
        }
        if fired {
            averages = [[0.0; 4]; 2];
            self.declare_change(f);
        }
        for avg in averages.iter_mut() {
            if !avg.iter().all(|a| a.is_finite()) {
                *avg = [0.0; 4];
            }
        }
        ((averages[0], averages[1]), window, fired)
    }

    /// The bookkeeping of a detected change (by the change detector or the jump test): the
    /// loss tests start again at the sample's clipped commands `f`, the change is counted and
    /// its sample kept (for `loss_delay`), and `last_change` is set.
    fn declare_change(&mut self, f: &[f64; 4]) {
        self.memory.loss = f.map(LossTest::restart);
        self.memory.changes += 1;
        self.memory.change_sample = self.memory.samples;
        self.last_change = true;
    }

    /// Each propeller's loss test ([`loss`]) on the first pass's whitened innovation; where one
    /// fires, the loss's variance is raised to at least `boost_loss^2` along `v = (dc, dg) =
    /// (df_hat, 1)`, a new loss at the same offset (adding `k v v'` keeps P positive
    /// semi-definite), capped.
    fn test_losses(&mut self, posterior: &Posterior, p: &mut Cov, cap: &[f64; N_THETA]) {
        let s = &self.settings;
        let beta = (s.ts / s.loss_window).min(1.0);
        let since = self
            .memory
            .samples
            .saturating_sub(self.memory.change_sample);
        if self.memory.changes > 0 && (since as f64) * s.ts < s.loss_delay {
            self.memory.loss = posterior.f.map(LossTest::restart);
            return;
        }
        let x = Gains::from_array(&posterior.x.into());
        let mut fired = false;
        for i in 0..N_PROPELLERS {
            let (u, learns) = &posterior.thrust_columns[i];
            let u = learns.then_some(u);
            let test = &mut self.memory.loss[i];
            if !test.update(
                beta,
                s.loss_threshold,
                posterior.f[i],
                u,
                &posterior.whitened,
            ) {
                continue;
            }
            let df = x.c[i] / x.g[i].max(G_MIN);
            let var = p[(G + i, G + i)];
            let k = (s.boost_loss * s.boost_loss - var).max(0.0);
            for (a, va) in [(C + i, df), (G + i, 1.0)] {
                for (b, vb) in [(C + i, df), (G + i, 1.0)] {
                    p[(a, b)] += k * va * vb;
                }
            }
            fired = true;
        }
        if fired {
            cap_covariance(p, cap);
            self.last_change = true;
        }
    }

    /// Keeps the posterior `x`, `p` and the detectors' averages, with the clipped thrust
    /// commands `f` of the sample, and predicts the actual thrusts of `f` at the posterior.
    fn commit(
        &mut self,
        x: &Vec11,
        p: &Cov,
        f: [f64; 4],
        (change_average, change_average_fast): ([f64; 4], [f64; 4]),
        escape_average: [f64; 4],
    ) {
        let post = Gains::from_array(&(*x).into());
        self.memory.gains = post;
        self.memory.covariance = p.transpose().into();
        self.memory.last_f = f;
        self.memory.change_average = change_average;
        self.memory.change_average_fast = change_average_fast;
        let s = &self.settings;
        for (reference, beta) in self
            .memory
            .gain_reference
            .iter_mut()
            .zip([s.detector_weight(), s.fast_detector_weight()])
        {
            for (r, g) in reference.iter_mut().zip(post.g) {
                *r = if self.last_change || !r.is_finite() {
                    g
                } else {
                    *r + beta * (g - *r)
                };
            }
        }
        self.memory.escape_average = escape_average;
        self.last_thrust = self.predicted_thrust();
    }

    /// The actual thrusts predicted at the last clipped commands by the current estimate.
    fn predicted_thrust(&self) -> [f64; 4] {
        let (post, f) = (&self.memory.gains, &self.memory.last_f);
        std::array::from_fn(|i| {
            if post.g[i] > 0.0 {
                (post.g[i] * f[i] + post.c[i]).max(0.0)
            } else {
                0.0
            }
        })
    }
}

/// What every pass of one sample's update shares.
#[derive(Clone)]
struct Prediction<'a> {
    /// The sample's measurement.
    m: &'a Measurement,
    /// The command held during the last period.
    command: &'a Command,
    /// The predicted mean (the last posterior).
    x: Vec11,
    /// The predicted covariance.
    p: Cov,
    /// The measurement noise variances `R`.
    r: [f64; 4],
    /// The bounds of the filter's coordinates.
    bounds: [(f64, f64); N_THETA],
    /// The drag's curvature term of the innovation covariance ([`drag_curvature`]).
    curvature: SMatrix<f64, 4, 4>,
}

/// One pass of the iterated update.
struct Pass {
    /// The innovation at the prediction, linearised at the pass's iterate.
    nu: nalgebra::Vector4<f64>,
    /// The Cholesky factor of its covariance, `S = L L'`.
    chol: nalgebra::Cholesky<f64, nalgebra::U4>,
    /// The escape test's averages of the pass's model.
    escape_average: [f64; 4],
    /// The posterior mean, clamped to the bounds.
    x: Vec11,
    /// The posterior covariance.
    p: Cov,
    /// The clipped thrust commands, N.
    f: [f64; 4],
    /// The Jacobian of the pass.
    h: SMatrix<f64, 4, N_THETA>,
}

impl Pass {
    /// Per propeller the whitened offset column `L^-1 d h / d c_i` (`Phi b_i`) and whether
    /// its gain learns (a non-zero gain column), for the loss tests.
    fn thrust_columns(&self) -> [(nalgebra::Vector4<f64>, bool); 4] {
        std::array::from_fn(|i| {
            let u = self
                .chol
                .l()
                .solve_lower_triangular(&self.h.column(C + i).into_owned())
                .unwrap_or_default();
            (u, self.h.column(G + i).iter().any(|&v| v != 0.0))
        })
    }

    /// The whitened innovation `L^-1 nu`, for the change detector and the NIS.
    fn whitened(&self) -> nalgebra::Vector4<f64> {
        self.chol
            .l()
            .solve_lower_triangular(&self.nu)
            .unwrap_or_default()
    }
}

/// The outcome of a sample's update.
struct Posterior {
    /// The posterior mean.
    x: Vec11,
    /// The posterior covariance, before the change detector.
    p: Cov,
    /// The clipped thrust commands, N.
    f: [f64; 4],
    /// The first pass's whitened innovation.
    whitened: nalgebra::Vector4<f64>,
    /// The first pass's escape averages.
    escape_average: [f64; 4],
    /// The first pass's whitened thrust columns and whether each gain learns
    /// ([`Pass::thrust_columns`]).
    thrust_columns: [(nalgebra::Vector4<f64>, bool); 4],
    /// The first pass's negative log-likelihood of the innovation, `(nu' S^-1 nu + ln det S)
    /// / 2` (without the constant).
    nll: f64,
}

/// Replaces the wind columns of `jacobian` by the drag's slope averaged over the wind's
/// uncertainty in `p` (see `model::drag_wind_slope`): no saddle at zero airspeed.
fn average_wind_slope(
    jacobian: &mut [[f64; N_THETA]; 4],
    nominal: &Params,
    m: &Measurement,
    wind: &[f64; 3],
    p: &Cov,
) {
    let spread = [
        p[(WIND, WIND)] + p[(WIND + 1, WIND + 1)],
        p[(WIND + 2, WIND + 2)],
    ];
    let jw = model::drag_wind_slope(nominal, m.state.eta[3], &m.state.nu, wind, spread);
    for j in 0..4 {
        jacobian[j][WIND..WIND + 3].copy_from_slice(&jw[j]);
    }
}

/// The kink `max(u, 0)` of each propeller's thrust at an iterate, `u = g f + c`, statistically
/// linearised ([`Identifier`]'s `model_at`).
struct Kink {
    /// The linear thrust `u` at the iterate, N.
    linear: [f64; 4],
    /// The rectified mean `E[max(u, 0)]` under the covariance: the predicted thrust, N.
    mean: [f64; 4],
    /// The slope of the predicted thrust in `u` for a propeller that learns (`Phi`, or 1 after
    /// an escape), else 0.
    slope: [f64; 4],
    /// The thrust variance the slope does not explain, N^2: noise along `b_i`.
    variance: [f64; 4],
}

impl Kink {
    /// The kink of each propeller at the iterate `x` with the covariance `p`.
    fn at(lin: &Linearisation, x: &Gains, p: &Cov, min_on_probability: f64) -> Self {
        let mut kink = Kink {
            linear: [0.0; 4],
            mean: [0.0; 4],
            slope: [0.0; 4],
            variance: [0.0; 4],
        };
        for i in 0..N_PROPELLERS {
            let f = lin.f[i];
            let (cc, cg, gg) = (p[(C + i, C + i)], p[(C + i, G + i)], p[(G + i, G + i)]);
            kink.linear[i] = x.g[i] * f + x.c[i];
            let spread = (cc + 2.0 * f * cg + f * f * gg).max(0.0).sqrt();
            let (phi, mean, var) = rectified(kink.linear[i], spread);
            kink.mean[i] = mean;
            if phi >= min_on_probability && phi > 0.0 {
                kink.slope[i] = phi;
                kink.variance[i] = (var - phi * phi * spread * spread).max(0.0);
            } else {
                kink.variance[i] = var;
            }
        }
        kink
    }

    /// The innovation `z - h(x)` with each propeller's thrust predicted by its mean.
    fn innovation(&self, lin: &Linearisation) -> [f64; 4] {
        let mut prediction = lin.h;
        for i in 0..N_PROPELLERS {
            for (pj, bj) in prediction.iter_mut().zip(lin.b[i].iter()) {
                *pj += (self.mean[i] - lin.thrust[i]) * bj;
            }
        }
        std::array::from_fn(|j| lin.z[j] - prediction[j])
    }

    /// The escape test of the propellers that do not learn: the thrust that would explain the
    /// innovation along `b_i` alone (least squares), averaged over the change detector's
    /// memory from `last`. Its standard deviation under noise alone is
    /// `sqrt(beta / (2 - beta) / b'R^-1 b)`; beyond `escape_sigma` of it the propeller learns
    /// with the linear model (its innovation taken at `u`, slope 1, no kink noise). Returns
    /// the new averages (0 for the propellers that learn anyway).
    fn escape(
        &mut self,
        lin: &Linearisation,
        innovation: &mut [f64; 4],
        last: &[f64; 4],
        settings: &IdentificationSettings,
        r: &[f64; 4],
    ) -> [f64; 4] {
        let beta = settings.detector_weight();
        let mut average = [0.0; 4];
        for i in 0..N_PROPELLERS {
            if self.slope[i] > 0.0 {
                continue;
            }
            let b = &lin.b[i];
            let brb: f64 = (0..4).map(|j| b[j] * b[j] / r[j]).sum();
            if brb <= 0.0 {
                continue;
            }
            let along = (0..4).map(|j| b[j] * innovation[j] / r[j]).sum::<f64>() / brb;
            average[i] = last[i] + beta * (along - last[i]);
            if average[i].abs() > settings.escape_sigma * (beta / (2.0 - beta) / brb).sqrt() {
                for j in 0..4 {
                    innovation[j] -= (self.linear[i] - self.mean[i]) * b[j];
                }
                self.slope[i] = 1.0;
                self.variance[i] = 0.0;
            }
        }
        average
    }

    /// `jacobian` with its propeller columns: `d h / d c_i = slope_i b_i` and, while the gain
    /// learns (`u > kink_margin`), `d h / d g_i = slope_i f_i b_i` (else 0).
    fn propeller_columns(
        &self,
        lin: &Linearisation,
        mut jacobian: [[f64; N_THETA]; 4],
        kink_margin: f64,
    ) -> SMatrix<f64, 4, N_THETA> {
        for i in 0..N_PROPELLERS {
            let b = &lin.b[i];
            let gain_learns = self.linear[i] > kink_margin;
            for j in 0..4 {
                jacobian[j][C + i] = self.slope[i] * b[j];
                jacobian[j][G + i] = if gain_learns {
                    self.slope[i] * lin.f[i] * b[j]
                } else {
                    0.0
                };
            }
        }
        SMatrix::<f64, 4, N_THETA>::from_fn(|j, k| jacobian[j][k])
    }

    /// The kink's extra noise along the thrust directions, `sum_i variance_i b_i b_i'`.
    fn noise(&self, lin: &Linearisation) -> SMatrix<f64, 4, 4> {
        let mut noise = SMatrix::<f64, 4, 4>::zeros();
        for i in 0..N_PROPELLERS {
            let b = &lin.b[i];
            for j in 0..4 {
                for k in 0..4 {
                    noise[(j, k)] += self.variance[i] * b[j] * b[k];
                }
            }
        }
        noise
    }
}

/// A thrust `max(u, 0)` with `u ~ N(mu, s^2)` (a rectified normal): `(Phi, mean, variance)`
/// with `Phi = P(u > 0)` (the slope of the mean in `mu`), `mean = mu Phi + s phi` and
/// `E[max(u, 0)^2] = (mu^2 + s^2) Phi + mu s phi`, `Phi` and `phi` the normal distribution and
/// density at `mu / s`. For `s` = 0 it is the hard kink.
pub(crate) fn rectified(mu: f64, s: f64) -> (f64, f64, f64) {
    if s.is_nan() || s <= 1e-12 * (1.0 + mu.abs()) {
        return if mu > 0.0 {
            (1.0, mu, 0.0)
        } else {
            (0.0, 0.0, 0.0)
        };
    }
    let t = mu / s;
    // Beyond 8 standard deviations the rectification changes nothing a double can hold
    // (Phi(-8) = 6e-16).
    if t > 8.0 {
        return (1.0, mu, s * s);
    }
    if t < -8.0 {
        return (0.0, 0.0, 0.0);
    }
    let cdf = 0.5 * erfc(-t * std::f64::consts::FRAC_1_SQRT_2);
    let pdf = (-0.5 * t * t).exp() / (2.0 * std::f64::consts::PI).sqrt();
    let mean = (mu * cdf + s * pdf).max(0.0);
    let second = (mu * mu + s * s) * cdf + mu * s * pdf;
    (cdf, mean, (second - mean * mean).max(0.0))
}

/// The complementary error function, to a fractional error below 1.2e-7 everywhere
/// (the Chebyshev fit of Numerical Recipes, `erfcc`).
pub(crate) fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// The second-order term of the drag in the innovation covariance, `1/2 tr(H_a P_w H_b P_w)`
/// (`H_a` the Hessian of force row `a` in the wind, `P_w` the wind's covariance): the error of
/// linearising the quadratic drag over the wind's uncertainty, counted as measurement noise.
/// It is what keeps the filter from believing a wind it has linearised at the wrong place:
/// near zero airspeed the drag's slope in the wind vanishes and a first-order filter would
/// take the (unknown) wind's force for information on the propellers, or a small slope at a
/// wrong wind for much information on the wind.
fn drag_curvature(
    s: &IdentificationSettings,
    m: &Measurement,
    wind: &[f64; 3],
    p: &Cov,
) -> SMatrix<f64, 4, 4> {
    let hess = model::drag_wind_hessian(&s.nominal, m.state.eta[3], &m.state.nu, wind);
    let pw = nalgebra::Matrix3::from_fn(|i, j| p[(WIND + i, WIND + j)]);
    let hp: [nalgebra::Matrix3<f64>; 3] =
        std::array::from_fn(|a| nalgebra::Matrix3::from_fn(|i, j| hess[a][i][j]) * pw);
    let mut out = SMatrix::<f64, 4, 4>::zeros();
    for a in 0..3 {
        for b in 0..3 {
            out[(a, b)] = 0.5 * (hp[a] * hp[b]).trace();
        }
    }
    out
}

/// Clamps the estimate to its safety bounds ([`IdentificationSettings`] `bounds`), which a run
/// does not reach (see [`GAIN_RANGE`]).
/// One sample `w` (whitened, 4 components) into the moving average `avg` of weight `beta`;
/// returns the average's chi-square statistic `|avg|^2 (2 - beta) / beta` (4 degrees of
/// freedom under white unit innovations).
fn average_chi2(avg: &mut [f64; 4], w: &nalgebra::Vector4<f64>, beta: f64) -> f64 {
    for j in 0..4 {
        avg[j] += beta * (w[j] - avg[j]);
    }
    avg.iter().map(|a| a * a).sum::<f64>() * (2.0 - beta) / beta
}

fn clamp_to_bounds(x: &mut Vec11, bounds: &[(f64, f64); N_THETA]) {
    for k in 0..N_THETA {
        x[k] = x[k].clamp(bounds[k].0, bounds[k].1);
    }
}

/// Scales row and column `k` of `p` by `sqrt(cap_k^2 / p_kk)` wherever the variance exceeds
/// its cap: `D P D` with a positive diagonal `D` stays symmetric positive semi-definite, keeps
/// the correlations and brings every variance to at most `cap_k^2`.
fn cap_covariance(p: &mut Cov, cap: &[f64; N_THETA]) {
    for k in 0..N_THETA {
        let v = p[(k, k)];
        let c = cap[k] * cap[k];
        if v > c {
            let f = (c / v).sqrt();
            for j in 0..N_THETA {
                p[(k, j)] *= f;
                p[(j, k)] *= f;
            }
            p[(k, k)] = c;
        }
    }
}
