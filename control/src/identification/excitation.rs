//! Null-space excitation: changing individual thrusts and angles without changing the net
//! force, so that what hover hides becomes visible (a proposal for the `qp` allocator).
//!
//! `T` (eq 4) maps the eight indirect forces `y = [H_1..H_4, V_1..V_4]` onto four axes, so it
//! has a four-dimensional null space, spanned by the orthonormal [`NULL_SPACE`]: the
//! horizontal pattern `(1, -1, 1, -1) / 2` (no net force, no yaw moment for any `Rp`) and the
//! three vertical patterns with zero sum (a Hadamard basis). A perturbation `dy = N alpha`
//! added to the allocator's forces leaves `T y` unchanged, so the tracking does not see it as
//! long as the identified faults are right; where they are wrong, it leaks a force of the size
//! of the error times the perturbation, which is exactly the signal that corrects them.
//!
//! Which direction: over a cycle of `alpha(t) = a sin(2 pi t / period) v` the information
//! `J' R^-1 J` gains `(n / 2) dJ' R^-1 dJ`, where `dJ` is the change of the model's Jacobian
//! (thrust offsets through the angle change, losses through the thrust and angle changes; the
//! wind columns do not change). To first order this lowers the prior-normalised posterior
//! covariance `P~ = D^-1 P D^-1` (`D = diag(prior_std)`) by `trace(P~ dI~ P~) =
//! |R^-1/2 dJ P D^-1|_F^2`, a quadratic form `v' G v` in the direction: the plan takes the
//! top eigenvector of `G`. Propellers with (almost) no thrust are left alone (their angle is
//! undefined and their thrust cannot go below zero), which restricts `v` to the null-space
//! directions that do not touch them.
//!
//! The amplitude is the largest within the user's budget (N per propeller), within half of
//! each propeller's thrust (so none crosses zero) and within its headroom to `f_max`.

use nalgebra::{DMatrix, SMatrix, SymmetricEigen};
use serde::{Deserialize, Serialize};

use super::model::{thrust_direction, Theta, DF, E, N_THETA, WIND};
use super::{IdentificationError, IdentificationSettings};
use crate::check::{check_rules, NON_NEGATIVE, POSITIVE};
use plant::N_PROPELLERS;

/// Orthonormal basis of the null space of `T` (eq 4) in the order `[H_1..H_4, V_1..V_4]`.
pub const NULL_SPACE: [[f64; 8]; 4] = [
    [0.5, -0.5, 0.5, -0.5, 0.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 0.0, 0.5, -0.5, 0.5, -0.5],
    [0.0, 0.0, 0.0, 0.0, 0.5, 0.5, -0.5, -0.5],
    [0.0, 0.0, 0.0, 0.0, 0.5, -0.5, -0.5, 0.5],
];

/// Settings of the excitation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExcitationSettings {
    /// Largest change of any propeller's force vector, N (the user's budget; 0 turns the
    /// excitation off).
    pub budget: f64,
    /// Period of the sinusoid, s.
    pub period: f64,
    /// Propellers with less actual thrust than this are not excited through the null space,
    /// N; they are probed instead (see [`Probe`]).
    pub min_thrust: f64,
    /// Amplitude of the angle-command dither of a propeller flagged stuck, rad (0: none).
    pub angle_probe: f64,
    /// The spread of thrust commands, N, over which the plan weighs a loss's error: the plan
    /// lowers the uncertainty of the actual thrusts at the current commands and at commands
    /// this far from them (see [`plan`]).
    #[serde(default = "default_command_spread")]
    pub command_spread: f64,
    /// The thrust, N, to which a constant tilt of the horizontal null-space pattern raises the
    /// lightest propeller while every propeller is movable (0: no tilt); see [`Excitation`].
    #[serde(default = "default_lift")]
    pub lift: f64,
}

/// Default `lift`, N: 2 N, the gain's `kink_margin` (1 N) plus the default budget (1 N). A
/// propeller below the kink margin does not learn its gain at all, and one just above it can
/// swing its thrust by at most half of it: its loss is invisible (a loss of 0.3 from 30 s of
/// the paper's propeller 3, at 0.3-1.5 N, was not seen before the 50 s step). Tilting all four
/// by the horizontal pattern `H = tau (1, -1, 1, -1)` changes no net force and no moment, raises
/// a vertical propeller's thrust to `sqrt(V^2 + tau^2)`, lets the excitation swing it by the
/// whole budget and shows its thrust in the yaw moment (`Rp sin mu` of arm, measured seven
/// times better than the vertical force, observability point 1).
pub const DEFAULT_LIFT: f64 = 2.0;

/// How fast the tilt changes, N/s: 0.5 N/s, so that a change of the tilt, which leaks a force
/// only through the identification error, is a slow ramp the position loop follows.
pub const LIFT_RATE: f64 = 0.5;

fn default_lift() -> f64 {
    DEFAULT_LIFT
}

/// Default `command_spread`, N: 5 N, a quarter of the paper's f_max: a loss's error `de`
/// misplaces `5 de` newtons over the commands of a manoeuvre (the paper's commands range over
/// 0-12 N), an offset's error its own size.
pub const DEFAULT_COMMAND_SPREAD: f64 = 5.0;

fn default_command_spread() -> f64 {
    DEFAULT_COMMAND_SPREAD
}

/// Default period, s: 2 s. A force that leaks at 0.5 Hz moves the hull by
/// `F / (M (2 pi / period)^2)`, 1.2 mm per newton with `M` = 82.8 kg, far inside the position
/// loop's bandwidth (`sqrt(kp)` = 0.3 rad/s, a 20 s period); and 200 samples per period at
/// Ts = 0.01 s sample it finely.
pub const DEFAULT_PERIOD: f64 = 2.0;
/// Default `min_thrust`, N: 0.5 N; below it an angle change of a 1 N budget would exceed
/// 2 rad.
pub const DEFAULT_MIN_THRUST: f64 = 0.5;

impl Default for ExcitationSettings {
    /// A 1 N budget (5 % of f_max), [`DEFAULT_PERIOD`], [`DEFAULT_MIN_THRUST`].
    fn default() -> Self {
        Self {
            budget: 1.0,
            period: DEFAULT_PERIOD,
            min_thrust: DEFAULT_MIN_THRUST,
            angle_probe: DEFAULT_ANGLE_PROBE,
            command_spread: DEFAULT_COMMAND_SPREAD,
            lift: DEFAULT_LIFT,
        }
    }
}

/// Default `angle_probe`, rad: 0.02 rad (1.1 degrees) is twice the stuck detector's default
/// travel per half period, so a stuck flag is re-confirmed (or cleared, should the servo follow
/// again) twice per period, and a servo that has freed moves its force by at most 2 % of its
/// thrust across its direction.
pub const DEFAULT_ANGLE_PROBE: f64 = 0.02;

impl ExcitationSettings {
    /// Refuses a negative or non-finite budget or threshold and a non-positive period.
    pub fn validate(&self) -> Result<(), IdentificationError> {
        Ok(check_rules(&[
            ("excitation.budget", self.budget, NON_NEGATIVE),
            ("excitation.period", self.period, POSITIVE),
            ("excitation.min_thrust", self.min_thrust, NON_NEGATIVE),
            ("excitation.angle_probe", self.angle_probe, NON_NEGATIVE),
            (
                "excitation.command_spread",
                self.command_spread,
                NON_NEGATIVE,
            ),
            ("excitation.lift", self.lift, NON_NEGATIVE),
        ])?)
    }
}

/// A planned excitation: `dy(t) = amplitude sin(2 pi t / period) shape`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExcitationPlan {
    /// The perturbation's shape in `[H_1..H_4, V_1..V_4]`, in the null space of `T`, scaled so
    /// that the largest propeller change `|(dH_i, dV_i)|` is 1 (all zeros when nothing can be
    /// excited).
    pub shape: [f64; 8],
    /// Peak amplitude, N: the largest change of any propeller's force vector.
    pub amplitude: f64,
    /// The first-order decrease of the prior-normalised posterior trace per unit amplitude
    /// squared and per sample, `v' G v` (0 when the excitation would teach nothing).
    pub score: f64,
}

/// The perturbation of the plan at time `t`: `amplitude sin(2 pi t / period) shape`, N.
pub fn perturbation(plan: &ExcitationPlan, settings: &ExcitationSettings, t: f64) -> [f64; 8] {
    let s = plan.amplitude * (std::f64::consts::TAU * t / settings.period).sin();
    std::array::from_fn(|k| s * plan.shape[k])
}

/// Plans the excitation for the forces the allocator asks of the propellers now, `y[i] =
/// (H_i, V_i)` (actual forces, N), with the identifier's estimate and covariance
/// ([`super::Identifier::theta`], [`super::Identifier::theta_covariance`]); propellers with
/// `movable[i] == false` (a stuck servo, one the allocator must not touch) are left alone.
///
/// Steps: the propellers to excite (movable, above `min_thrust`, not dead); the null-space
/// directions that leave the others alone; the most informative of them (the top eigenvector
/// of `G`); its shape scaled to a largest propeller change of 1; the amplitude.
pub fn plan(
    settings: &IdentificationSettings,
    excitation: &ExcitationSettings,
    theta: &Theta,
    covariance: &[[f64; N_THETA]; N_THETA],
    y: &[[f64; 2]; 4],
    movable: &[bool; 4],
) -> ExcitationPlan {
    let thrust: [f64; 4] = std::array::from_fn(|i| y[i][0].hypot(y[i][1]));
    let forces = Forces {
        y,
        thrust,
        excited: std::array::from_fn(|i| {
            movable[i]
                && thrust[i] > excitation.min_thrust.max(f64::MIN_POSITIVE)
                && theta.e[i] < 1.0
        }),
    };
    if excitation.budget <= 0.0 || !forces.excited.iter().any(|&x| x) {
        return ExcitationPlan::default();
    }
    let f_max = settings.nominal.f_max;
    let angle_only: [bool; 4] = std::array::from_fn(|i| {
        let (down, up) = thrust_room(f_max, theta, &forces, i);
        forces.excited[i] && down.min(up) < ROOM_FRACTION * excitation.budget
    });
    let basis = free_basis(&forces, &angle_only);
    let Some((mut shape, score)) =
        most_informative(settings, excitation, theta, covariance, &forces, &basis)
    else {
        return ExcitationPlan::default();
    };
    let largest = (0..N_PROPELLERS)
        .map(|i| shape[i].hypot(shape[N_PROPELLERS + i]))
        .fold(0.0, f64::max);
    if largest <= 0.0 || !largest.is_finite() {
        return ExcitationPlan::default();
    }
    for x in shape.iter_mut() {
        *x /= largest;
    }
    let amplitude = amplitude(
        excitation.budget,
        settings.nominal.f_max,
        theta,
        &forces,
        &shape,
    );
    ExcitationPlan {
        shape,
        amplitude: amplitude.max(0.0),
        score: score / (largest * largest),
    }
}

/// The propellers as the plan sees them.
struct Forces<'a> {
    /// The actual forces `(H_i, V_i)` asked of them now, N.
    y: &'a [[f64; 2]; 4],
    /// Their magnitudes, the actual thrusts, N.
    thrust: [f64; 4],
    /// Which propellers the plan moves.
    excited: [bool; 4],
}

impl Forces<'_> {
    /// The angle of propeller `i`'s force, `atan2(H_i, -V_i)` (eq 3: `H = a sin mu`,
    /// `V = -a cos mu`).
    fn angle(&self, i: usize) -> f64 {
        self.y[i][0].atan2(-self.y[i][1])
    }

    /// The part of a perturbation `dy` of propeller `i` along its force: its thrust change.
    fn along(&self, i: usize, dy: &[f64; 8]) -> f64 {
        let (s, c) = self.angle(i).sin_cos();
        s * dy[i] - c * dy[N_PROPELLERS + i]
    }
}

/// A propeller whose thrust command has less room than this fraction of the budget below it
/// (to 0) or above it (to `f_max`) is excited across its force only (its angle), not along it:
/// a sinusoid along its force would be clipped on one side and leak a force.
const ROOM_FRACTION: f64 = 0.1;

/// How far propeller `i`'s actual thrust may fall and rise, N, before its command `a / g - df`
/// reaches 0 or `f_max`.
fn thrust_room(f_max: f64, theta: &Theta, forces: &Forces, i: usize) -> (f64, f64) {
    let g = (1.0 - theta.e[i]).max(super::model::G_MIN);
    let command = forces.thrust[i] / g - theta.df[i];
    ((g * command).max(0.0), (g * (f_max - command)).max(0.0))
}

/// The null-space directions that leave the propellers that are not excited alone and do not
/// move the angle-only ones along their force, as perturbations `[H_1..H_4, V_1..V_4]`: the
/// null space of the constraint rows `C` (unit rows `H_i`, `V_i` of a frozen propeller, the
/// direction of the force of an angle-only one) applied to [`NULL_SPACE`], from the
/// eigenvectors of `(C N')'(C N')` with a zero eigenvalue. All of [`NULL_SPACE`] when there is
/// no constraint.
fn free_basis(forces: &Forces, angle_only: &[bool; 4]) -> Vec<[f64; 8]> {
    let mut rows: Vec<[f64; 8]> = Vec::new();
    for i in 0..N_PROPELLERS {
        if !forces.excited[i] {
            for r in [i, N_PROPELLERS + i] {
                let mut row = [0.0; 8];
                row[r] = 1.0;
                rows.push(row);
            }
        } else if angle_only[i] {
            let (s, c) = forces.angle(i).sin_cos();
            let mut row = [0.0; 8];
            row[i] = s;
            row[N_PROPELLERS + i] = -c;
            rows.push(row);
        }
    }
    if rows.is_empty() {
        return NULL_SPACE.to_vec();
    }
    let c = DMatrix::from_fn(rows.len(), 4, |r, k| {
        (0..8).map(|j| rows[r][j] * NULL_SPACE[k][j]).sum::<f64>()
    });
    let eig = SymmetricEigen::new(c.transpose() * &c);
    (0..4)
        .filter(|&k| eig.eigenvalues[k].abs() < 1e-12)
        .map(|k| {
            let v = eig.eigenvectors.column(k);
            std::array::from_fn(|row| (0..4).map(|b| NULL_SPACE[b][row] * v[b]).sum())
        })
        .collect()
}

/// The combination of `basis` that teaches the identifier most, with its score: the top
/// eigenvector `v` of `G_kl = <A_k, A_l>`, `A_k = R^-1/2 dJ_k P D^-1` (`P` the covariance,
/// `D` the priors), and `v' G v`. `None` when there is no direction or it would teach nothing.
fn most_informative(
    settings: &IdentificationSettings,
    excitation: &ExcitationSettings,
    theta: &Theta,
    covariance: &[[f64; N_THETA]; N_THETA],
    forces: &Forces,
    basis: &[[f64; 8]],
) -> Option<([f64; 8], f64)> {
    if basis.is_empty() {
        return None;
    }
    let t = settings.nominal.allocation_matrix();
    let r = settings.noise_variance();
    let p = SMatrix::<f64, N_THETA, N_THETA>::from_fn(|a, b| covariance[a][b])
        * force_weights(settings, excitation, theta, forces);
    let a_mats: Vec<SMatrix<f64, 4, N_THETA>> = basis
        .iter()
        .map(|dy| jacobian_change(&t, &r, theta, forces, dy) * p)
        .collect();
    let n = basis.len();
    let g = DMatrix::from_fn(n, n, |k, l| a_mats[k].dot(&a_mats[l]));
    let eig = SymmetricEigen::new(g);
    let (best, score) =
        eig.eigenvalues
            .iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |acc, (k, &v)| if v > acc.1 { (k, v) } else { acc },
            );
    if !(score.is_finite() && score > 0.0) {
        return None;
    }
    let v = eig.eigenvectors.column(best);
    let shape = std::array::from_fn(|row| (0..n).map(|k| basis[k][row] * v[k]).sum());
    Some((shape, score))
}

/// The factor `L` of the objective's weight `W = L L'`: `trace(W P)` is the variance, N^2,
/// of the forces the controller relies on. Per propeller the actual thrust
/// `a = (1 - e)(f + df)` at the commands `f' = f +- command_spread` around the current one:
/// `da = g d(df) - (f + df) de` at `f` (the column `(g, -a / g)` in the rows `df_i, e_i`)
/// and `command_spread de` for the spread (`(0, command_spread)`), so an offset counts by the
/// newtons it misplaces now and a loss by the newtons it misplaces over the commands the
/// allocator may ask for. The wind by the drag force its error makes on a hull at rest in the
/// estimated wind, the slope `2 k |w|` (horizontal and vertical drag constants `k`): an
/// unknown wind in calm air changes the drag only to second order.
fn force_weights(
    settings: &IdentificationSettings,
    excitation: &ExcitationSettings,
    theta: &Theta,
    forces: &Forces,
) -> SMatrix<f64, N_THETA, N_THETA> {
    let mut l = SMatrix::<f64, N_THETA, N_THETA>::zeros();
    for i in 0..N_PROPELLERS {
        let g = (1.0 - theta.e[i]).max(super::model::G_MIN);
        l[(DF + i, DF + i)] = g;
        l[(E + i, DF + i)] = -forces.thrust[i] / g;
        l[(E + i, E + i)] = excitation.command_spread;
    }
    let n = &settings.nominal;
    let kh = 0.5 * n.rho * n.cd_h * n.area_h;
    let kv = 0.5 * n.rho * n.cd_v * n.area_v;
    let w = &theta.wind;
    let horizontal = 2.0 * kh * w[0].hypot(w[1]);
    l[(WIND, WIND)] = horizontal;
    l[(WIND + 1, WIND + 1)] = horizontal;
    l[(WIND + 2, WIND + 2)] = 2.0 * kv * w[2].abs();
    l
}

/// `R^-1/2 dJ` for the perturbation `dy`: the change of the model's Jacobian when the excited
/// propellers' forces move by `dy`, along each force (thrust change `da`) and across it (angle
/// change `dmu = d_across / a`). Offsets see the angle change, `g db_i/dmu dmu`; losses the
/// thrust and the angle change, `-(da / g) b_i - (a / g) db_i/dmu dmu`; the wind columns do
/// not change.
fn jacobian_change(
    t: &[[f64; 8]; 4],
    r: &[f64; 4],
    theta: &Theta,
    forces: &Forces,
    dy: &[f64; 8],
) -> SMatrix<f64, 4, N_THETA> {
    let mut dj = SMatrix::<f64, 4, N_THETA>::zeros();
    for i in 0..N_PROPELLERS {
        if !forces.excited[i] {
            continue;
        }
        let a = forces.thrust[i];
        let mu = forces.angle(i);
        let (s, c) = mu.sin_cos();
        let (dh, dv) = (dy[i], dy[N_PROPELLERS + i]);
        // Along the force (thrust change) and across it (angle change).
        let da = s * dh - c * dv;
        let dmu = (c * dh + s * dv) / a;
        let g = 1.0 - theta.e[i];
        let b = thrust_direction(t, i, mu);
        let db: [f64; 4] = std::array::from_fn(|row| t[row][i] * c + t[row][N_PROPELLERS + i] * s);
        for j in 0..4 {
            dj[(j, DF + i)] = g * db[j] * dmu;
            dj[(j, E + i)] = -(da / g) * b[j] - (a / g) * db[j] * dmu;
        }
    }
    for j in 0..4 {
        let w = 1.0 / r[j].sqrt();
        for k in 0..N_THETA {
            dj[(j, k)] *= w;
        }
    }
    dj
}

/// The largest amplitude of `shape` within the budget, within half of each excited
/// propeller's thrust (so none crosses zero) and within the room of its command (the command
/// behind the thrust, `a / g - df`, stays in [0, f_max], [`thrust_room`]).
fn amplitude(budget: f64, f_max: f64, theta: &Theta, forces: &Forces, shape: &[f64; 8]) -> f64 {
    let mut amplitude = budget;
    for i in 0..N_PROPELLERS {
        if !forces.excited[i] {
            continue;
        }
        let da = forces.along(i, shape).abs();
        if da > 1e-9 {
            let (down, up) = thrust_room(f_max, theta, forces, i);
            amplitude = amplitude
                .min(0.5 * forces.thrust[i] / da)
                .min(down.min(up) / da);
        }
    }
    amplitude
}

/// What the excitation adds to the allocation at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Probe {
    /// The null-space perturbation of the propellers' forces, N, `[H_1..H_4, V_1..V_4]`
    /// (`T dy = 0`): to be added to the allocator's forces before eq (26).
    pub dy: [f64; 8],
    /// Thrust-command additions, N, `>= 0`, for movable propellers believed off even with the
    /// probe (`(1 - e) (f + df + budget) <= 0` at the estimate): such a propeller is modulated by
    /// `budget (1 - cos(4 pi t / period)) / 2` on its command, uncompensated. If it really
    /// produces nothing the net force does not change; if it does, the leaked force is the
    /// evidence that brings its offset back (a propeller on the flat side of its kink, or
    /// dead, is otherwise invisible for ever).
    pub thrust: [f64; 4],
    /// Angle-command additions, rad, for propellers flagged stuck:
    /// `angle_probe sin(2 pi t / period)`, so that the stuck detector sees the command move
    /// and can clear the flag when the servo follows again (an allocator that commands a stuck
    /// propeller exactly where it is stuck would otherwise never learn that it has freed).
    pub angle: [f64; 4],
}

/// The thrust command behind a believed actual force `y[i]`: `|y| / (1 - e) - df` (`f` = 0 for
/// a force of zero, which the identified offset alone may explain).
fn command_thrust(theta: &Theta, y: &[[f64; 2]; 4], i: usize) -> f64 {
    let a = y[i][0].hypot(y[i][1]);
    if a <= 0.0 {
        return 0.0;
    }
    a / (1.0 - theta.e[i]).max(super::model::G_MIN) - theta.df[i]
}

/// Whether the estimate says propeller `i` gives no thrust even with the probe on its command.
fn believed_off(theta: &Theta, f: &f64, i: usize, excitation: &ExcitationSettings) -> bool {
    theta.e[i] >= 1.0 || f.max(0.0) + excitation.budget + theta.df[i] <= 0.0
}

/// The excitation as a signal: `dy(t) = amplitude sin(2 pi t / period) shape` and the probes,
/// re-planned only at the zero crossings of the sinusoid (every half period), where every part
/// is zero, so that a new direction, amplitude or set of probed propellers never makes the
/// commands jump; the new shape's sign is chosen to continue the old one. Serialisable, for
/// FMU states.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Excitation {
    /// The plan in force.
    pub plan: ExcitationPlan,
    /// Which propellers are thrust-probed until the next plan.
    pub probed: [bool; 4],
    /// Time of the next re-plan, s (`None` before the first).
    pub next_plan: Option<f64>,
    /// The tilt `tau` of the horizontal null-space pattern in force, N (`dH = tau (1, -1, 1,
    /// -1)`), moved toward the one that lifts the lightest propeller to `lift` at
    /// [`LIFT_RATE`].
    #[serde(default)]
    pub tilt: f64,
}

/// The horizontal null-space pattern's signs, `(1, -1, 1, -1)` (twice [`NULL_SPACE`]'s first
/// row).
const TILT: [f64; 4] = [1.0, -1.0, 1.0, -1.0];

/// The tilt that lifts the lightest propeller of `y` to `lift` (the smallest in magnitude
/// that does, searched over +-2 `lift` in steps of `lift / 40`), or the one that lifts it most
/// when none does; 0 when the lightest is already at `lift`, when a propeller may not move, is
/// dead or below `min_thrust` (the pattern moves all four, and a propeller held at zero thrust
/// by its offset has no command room to follow it).
fn wanted_tilt(
    excitation: &ExcitationSettings,
    theta: &Theta,
    y: &[[f64; 2]; 4],
    movable: &[bool; 4],
) -> f64 {
    let lift = excitation.lift;
    let lightest = |tau: f64| {
        (0..N_PROPELLERS)
            .map(|i| (y[i][0] + TILT[i] * tau).hypot(y[i][1]))
            .fold(f64::INFINITY, f64::min)
    };
    if lift <= 0.0
        || !movable.iter().all(|&m| m)
        || theta.e.iter().any(|&e| e >= 1.0)
        || lightest(0.0) >= lift
        || lightest(0.0) < excitation.min_thrust
    {
        return 0.0;
    }
    let mut best = (0.0, lightest(0.0));
    for k in 1..=80 {
        for tau in [k as f64 * lift / 40.0, -(k as f64) * lift / 40.0] {
            let m = lightest(tau);
            if m >= lift {
                return tau;
            }
            if m > best.1 {
                best = (tau, m);
            }
        }
    }
    best.0
}

impl Excitation {
    /// The excitation at time `t`, re-planning first if a half period has passed; arguments
    /// as for [`plan`], with `movable[i] == false` for a propeller flagged stuck (it gets the
    /// angle probe and nothing else).
    #[allow(clippy::too_many_arguments)]
    pub fn probe(
        &mut self,
        settings: &IdentificationSettings,
        excitation: &ExcitationSettings,
        t: f64,
        theta: &Theta,
        covariance: &[[f64; N_THETA]; N_THETA],
        y: &[[f64; 2]; 4],
        movable: &[bool; 4],
    ) -> Probe {
        let wanted = if self.probed.iter().any(|&p| p) {
            0.0
        } else {
            wanted_tilt(excitation, theta, y, movable)
        };
        let step = LIFT_RATE * settings.ts;
        self.tilt += (wanted - self.tilt).clamp(-step, step);
        if !self.tilt.is_finite() {
            self.tilt = 0.0;
        }
        let tilt = self.tilt;
        let lifted: [[f64; 2]; 4] = std::array::from_fn(|i| [y[i][0] + TILT[i] * tilt, y[i][1]]);
        let y = &lifted;
        if self.next_plan.is_none_or(|next| t >= next) {
            let mut fresh = plan(settings, excitation, theta, covariance, y, movable);
            let dot: f64 = (0..8).map(|k| fresh.shape[k] * self.plan.shape[k]).sum();
            if dot < 0.0 {
                for x in fresh.shape.iter_mut() {
                    *x = -*x;
                }
            }
            self.plan = fresh;
            self.probed = std::array::from_fn(|i| {
                movable[i] && believed_off(theta, &command_thrust(theta, y, i), i, excitation)
            });
            let half = 0.5 * excitation.period;
            self.next_plan = Some(((t / half).floor() + 1.0) * half);
        }
        let phase = std::f64::consts::TAU * t / excitation.period;
        let lift = 0.5 * excitation.budget * (1.0 - (2.0 * phase).cos());
        let mut dy = perturbation(&self.plan, excitation, t);
        for i in 0..N_PROPELLERS {
            dy[i] += TILT[i] * tilt;
        }
        Probe {
            dy,
            thrust: std::array::from_fn(|i| if self.probed[i] { lift } else { 0.0 }),
            angle: std::array::from_fn(|i| {
                if movable[i] {
                    0.0
                } else {
                    excitation.angle_probe * phase.sin()
                }
            }),
        }
    }
}
