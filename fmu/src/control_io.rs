//! The controller's variable blocks, declared once and shared by `AerostatController` and
//! `AerostatFTC`: the setpoint, the measurements and what the controller is told of the faults
//! (controller only), the controller parameters and the controller outputs.
//!
//! Names are the contract (`docs/architecture.md`); i = 1..4 is a propeller, j = 1..4 an axis
//! (x/u, y/v, z/w, psi/r for gains; Fx, Fy, Fz, Mpsi for forces).

use control::identification::excitation::ExcitationSettings;
use control::{
    Compensation, ControlOutput, Controller, ControllerSettings, FaultKnowledge, Gains,
    KnownHealth, Measurement, Mode, ObserverSettings, ReconfigureSettings, YawMode,
    MAX_COMMAND_DELAY,
};
use fmi2_export::block;
use fmi2_export::description::DefaultExperiment;
use fmi2_export::prelude::*;
use fmi2_export::values::VarError;
use plant::Params;

use crate::enums::{ALLOCATOR, COMPENSATION, FAULT_KNOWLEDGE, YAW_MODE};
use crate::plant_io::{self, ACCELERATIONS, ACCELERATION_DOC, DIRECT, MU_DOC, STATE};

/// The paper's tracking scenario (section 4.2.3): 200 s at the 0.01 s sample period.
pub const PAPER_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start_time: 0.0,
    stop_time: control::PAPER_DURATION,
    step_size: 0.01,
};

/// `alloc_status` before the first sample (only `AerostatFTC` can show it: the controller FMU
/// computes a sample at its first communication point).
pub const STATUS_NO_SAMPLE: i32 = -1;

/// `alloc_status` code of an allocation status: 0 exact, 1 solved, 2 fallback, 3 pinv.
pub fn status_code(status: &control::AllocStatus) -> i32 {
    use control::AllocStatus as S;
    match status {
        S::Exact => 0,
        S::Solved => 1,
        S::Fallback(_) => 2,
        S::Pinv => 3,
    }
}

/// The units of the plant plus those of the gains.
pub fn units() -> Vec<Unit> {
    let mut units = plant_io::units();
    units.extend([
        Unit::si("1/s", 0, 0, -1, 0),
        Unit::si("1/s2", 0, 0, -2, 0),
        Unit::si("1/s3", 0, 0, -3, 0),
    ]);
    units
}

/// The controlled coordinates of index j, as named in descriptions.
const AXES: [&str; 4] = ["x/u", "y/v", "z/w", "psi/r"];

fn per_axis(template: &str) -> [String; 4] {
    AXES.map(|a| template.replace("{a}", a))
}

fn per_force_axis(template: &str) -> [String; 4] {
    DIRECT.map(|(a, _)| template.replace("{a}", a))
}

fn defaults() -> ControllerSettings {
    ControllerSettings::default()
}

block! {
    /// The setpoint, starting at the paper's target `P_c(-20, -10, 30, 0)` so that the default
    /// experiment is the paper's tracking run (section 4.2.3).
    pub struct Setpoint {
        setpoint: Reals<4> = input("x_c", 0.0).names(["x_c", "y_c", "z_c", "psi_c"]).starts(&control::PAPER_TARGET)
            .units(&["m", "m", "m", "rad"])
            .docs(["Target north position x_c (eq 22; paper: -20 m)", "Target east position y_c (eq 22; paper: -10 m)",
                   "Target down position z_c (eq 22; paper: 30 m)", "Target yaw psi_c (eq 22; paper: 0)"])
            => "The setpoint x_c y_c z_c psi_c",
    }
}

block! {
    /// What the controller measures: the plant's outputs of the same names, as inputs.
    pub struct Measurements {
        state: Reals<8> = input("x", 0.0).names(STATE.map(|s| s.0)).units(&STATE.map(|s| s.1))
            .docs(STATE.map(|s| format!("Measured (plant output `{}`): {}", s.0, s.2)))
            => "Measured state x ... r",
        nu_dot: Reals<4> = input("udot", 0.0).names(ACCELERATIONS.map(|a| a.0)).units(&ACCELERATIONS.map(|a| a.1))
            .docs(ACCELERATIONS.map(|a| format!("Measured (plant output `{}`): {}", a.0, ACCELERATION_DOC.replace("{name}", a.0))))
            => "Measured body accelerations udot ... rdot",
        mu: Reals<4> = input("mu", 0.0).unit("rad").doc(format!("Measured (plant output `mu[{{i}}]`): {MU_DOC}"))
            => "Measured propeller angles mu[i]",
    }
}

block! {
    /// What the controller is told of the faults, named like the plant's fault inputs.
    pub struct KnownFaults {
        e: Reals<4> = input("fault.e", 0.0).range(0.0, 1.0) => "Known efficiency loss of propeller {i} (fault detection and isolation): its thrust cone shrinks and the observer scales by 1 - e",
        stuck: Booleans<4> = input("fault.stuck", false) => "Propeller {i} is known to be stuck at fault.mu_stuck[{i}]",
        mu_stuck: Reals<4> = input("fault.mu_stuck", 0.0).unit("rad") => "Known stuck angle of propeller {i} (used while fault.stuck[{i}])",
    }
}

block! {
    /// The controller parameters, with the control crate's defaults (the paper's gains of
    /// section 4.2.3, P = 0.1, pinv allocation, force compensation, Ts = 0.01 s).
    pub struct ControlParams {
        allocator: Enum<Mode> = ALLOCATOR.parameter("allocator", defaults().allocator).tunable() => "Allocation method; may be switched between steps",
        compensation: Enum<Compensation> = COMPENSATION.parameter("compensation", defaults().compensation).tunable() => "Fault compensation; may be switched between steps",
        yaw_mode: Enum<YawMode> = YAW_MODE.parameter("yaw_mode", defaults().yaw) => "Yaw command mode",
        kp: Reals<4> = tunable("kp", 0.0).starts(&defaults().gains.kp).unit("1/s2").min(0.0)
            .docs(per_axis("Proportional gain of eq (22) for {a} (paper, section 4.2.3); tunable")) => "Proportional gains",
        ki: Reals<4> = tunable("ki", 0.0).starts(&defaults().gains.ki).unit("1/s3").min(0.0)
            .docs(per_axis("Integral gain of eq (22) for {a} (paper, section 4.2.3); tunable")) => "Integral gains",
        kd: Reals<4> = tunable("kd", 0.0).starts(&defaults().gains.kd).unit("1/s").min(0.0)
            .docs(per_axis("Derivative gain of eq (22) for {a} (paper, section 4.2.3); tunable")) => "Derivative gains",
        p: Reals<4> = parameter("P", 0.0).starts(&defaults().observer.p).unit("1/s").min(0.0)
            => "Observer gain P of eq (18) for the thrust offset of propeller {i} (paper: 0.1)",
        threshold: Real = parameter("observer_threshold", defaults().observer.threshold).min(0.0)
            => "Singular-value threshold of the observer's solve: directions of T S_f below it are frozen",
        w_alloc: Reals<4> = tunable("w_alloc", 0.0).starts(&defaults().weights).min(0.0)
            .docs(per_force_axis("Allocation weight W of axis {a}; tunable, not all zero")) => "Allocation weights",
        ts: Real = parameter("Ts", defaults().ts).unit("s").min(0.0)
            => "Controller sample period; masters should step the controller with h = Ts",
        fault_knowledge: Enum<FaultKnowledge> = FAULT_KNOWLEDGE.parameter("fault_knowledge", FaultKnowledge::Estimated)
            => "Where the fault knowledge comes from: told (the fault.* inputs and the paper's observer) or estimated (the fault identifier; no fault.* input is read)",
        accel_noise_assumed: Real = parameter("accel_noise_assumed", defaults().accel_noise).unit("m/s2").min(1e-6)
            => "Accelerometer noise the fault identifier assumes (a weighting of each sample against the faults' drift; keep it at or above the actual noise)",
        excitation_budget: Real = parameter("excitation_budget", defaults().excitation.budget).unit("N").min(0.0)
            => "Largest change of any propeller's force the identifier's null-space excitation may make with qp (0 turns it off; the net force is unchanged)",
    }
}

block! {
    /// The controller's outputs.
    pub struct ControlOutputs {
        f_cmd: Reals<4> = output("f_cmd").unit("N") => "Thrust command of propeller {i} (eq 26 or the qp allocator), in [0, f_max]",
        mu_cmd: Reals<4> = output("mu_cmd").unit("rad") => "Vectoring-angle command of propeller {i} (eq 26), in (-pi, pi]",
        d_hat: Reals<4> = output("d_hat").unit("N") => "Thrust-offset estimate of propeller {i} after this sample's observer update (eq 20)",
        fault_force: Reals<4> = output("D").units(&DIRECT.map(|d| d.1))
            .docs(per_force_axis("Estimated fault force of axis {a} (eq 21), with the measured angles")) => "Estimated fault force D (eq 21)",
        pid_force: Reals<4> = output("U").units(&DIRECT.map(|d| d.1))
            .docs(per_force_axis("PID force of axis {a} in body axes (eq 23)")) => "PID force U (eq 23)",
        demand: Reals<4> = output("F_des").units(&DIRECT.map(|d| d.1))
            .docs(per_force_axis("Demanded force of axis {a} handed to the allocator (eq 24: U - D with compensation = force)"))
            => "Demanded force F_des (eq 24)",
        alloc_error: Real = output("alloc_error") => "Weighted allocation error sqrt((T y - F_des)' W (T y - F_des)) of the command",
        alloc_status: Integer = output("alloc_status")
            => "How the allocation was obtained: 0 exact (qp, unconstrained optimum feasible), 1 solved (qp, Clarabel), 2 fallback (qp, scaled pinv after a solver failure), 3 pinv; -1 no sample yet",
        alloc_iterations: Integer = output("alloc_iterations") => "Clarabel iterations of the allocation (0 for exact and pinv)",
        saturated: Boolean = output("saturated") => "A thrust limit binds: a command was clipped or a thrust cone is active",
        dmu_meas: Reals<4> = output("dmu_meas").unit("rad")
            => "Measured angle offset of propeller {i}: mu[{i}] minus the last angle command, wrapped (0 at the first sample)",
        sigma_min: Real = output("observer_sigma_min")
            => "Smallest singular value of T S_f(mu) diag(1 - e) in the observer's solve; directions below observer_threshold are frozen (0 at the first sample, when nothing is observed yet)",
        e_hat: Reals<4> = output("e_hat") => "Efficiency-loss estimate of propeller {i} (told: the fault.e input)",
        stuck_hat: Booleans<4> = output("stuck_hat") => "Propeller {i} is taken as stuck (estimated: its measured angle does not follow its command)",
        mu_stuck_hat: Reals<4> = output("mu_stuck_hat").unit("rad") => "Stuck angle of propeller {i} while stuck_hat[{i}], else its measured angle",
        wind_hat: Reals<3> = output("wind_hat_x").names(["wind_hat_x", "wind_hat_y", "wind_hat_z"]).unit("m/s")
            .docs(["x", "y", "z"].map(|a| format!("Wind estimate along inertial {a} (0 when told: nothing is estimated of it)")))
            => "Wind estimate, inertial frame",
        d_hat_std: Reals<4> = output("d_hat_std").unit("N")
            => "Standard deviation of d_hat[{i}], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)",
        e_hat_std: Reals<4> = output("e_hat_std") => "Standard deviation of e_hat[{i}], at most the prior (0.05): at the prior nothing is known of it (told: 0)",
        wind_hat_std: Reals<3> = output("wind_hat_std_x").names(["wind_hat_std_x", "wind_hat_std_y", "wind_hat_std_z"]).unit("m/s")
            .docs(["x", "y", "z"].map(|a| format!("Standard deviation of wind_hat_{a}, at most the prior (3 m/s horizontally, 0.5 m/s vertically)")))
            => "Standard deviations of the wind estimate",
        stuck_evidence: Reals<4> = output("stuck_evidence").unit("rad")
            => "Commanded angle travel that propeller {i}'s measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)",
        solver_builds: Integer = output("alloc_solver_builds") => "Clarabel solvers the qp allocator has built since instantiation: one at its first solver call, then one per change of the set of stuck propellers or floor cuts (0 with pinv)",
    }
}

block! {
    /// The reconfiguration of `yaw_mode = reconfigure` (issue 12): its parameters and outputs,
    /// declared after every older variable so that no value reference moved.
    pub struct Reconfig {
        enter_margin: Real = parameter("reconfigure_enter_margin", reconfigure_defaults().enter_margin).min(1.0)
            => "yaw_mode = reconfigure gives up the yaw setpoint when the steady demand's attainable margin at psi_c falls below this",
        exit_margin: Real = parameter("reconfigure_exit_margin", reconfigure_defaults().exit_margin).min(1.0)
            => "... and returns to psi_c when the margin there is back at or above this (at least reconfigure_enter_margin: the hysteresis)",
        heading_rate: Real = parameter("heading_rate_max", reconfigure_defaults().heading_rate).unit("rad/s").min(0.0)
            => "Largest rate of the yaw command with yaw_mode = reconfigure (setpoint yaw changes are followed at this rate too)",
        demand_tau: Real = parameter("reconfigure_demand_tau", reconfigure_defaults().demand_tau).unit("s").min(0.0)
            => "Time constant of the filters of the heading demand (the PID force) and of the closing speed",
        stalemate_time: Real = parameter("stalemate_time", reconfigure_defaults().stalemate_time).unit("s").min(0.0)
            => "A demand unattainable at the commanded heading while the aerostat does not close on its target for this long is a stalemate: the heading rule engages",
        closing_speed: Real = parameter("stalemate_closing_speed", reconfigure_defaults().closing_speed).unit("m/s").min(0.0)
            => "Closing speed on the target below which the aerostat counts as not closing",
        arrival_radius: Real = parameter("arrival_radius", reconfigure_defaults().arrival_radius).unit("m").min(0.0)
            => "Within this distance of the target no stalemate is declared (a latched one stays until the setpoint moves) and an engaged rule holds its heading",
        attainable_margin: Real = output("attainable_margin")
            => "yaw_mode = reconfigure: margin of the steady demand (weight minus buoyancy, the believed wind's drag, the PID's integral force) at the commanded heading for the believed faults; above 1 the propellers can hold the aerostat at rest there. -1 in the other yaw modes (not computed); 0 before the first sample",
        reconfigured: Boolean = output("reconfigured")
            => "yaw_mode = reconfigure: the yaw setpoint is given up (unattainable demand at psi_c, or a stalemate)",
        stalemate: Boolean = output("stalemate")
            => "A stalemate is latched (until the setpoint moves): the demand was unattainable and the aerostat did not close on its target for stalemate_time",
        psi_cmd: Real = output("psi_cmd").unit("rad")
            => "The yaw the PID tracked this sample: psi_c, the bearing (toward_target) or the reconfigured heading (0 before the first sample)",
    }
}

block! {
    /// How the controller is coupled to its plant, declared after every older variable so that
    /// no value reference moved (`AerostatController` only: inside `AerostatFTC` each command
    /// acts at once).
    pub struct Coupling {
        command_delay: Integer = parameter("command_delay", 0)
            => "Samples between issuing a command and the first measurement that shows it, beyond the period it is held: 0 when the plant applies each command from the communication point where it is read (a Gauss-Seidel master at h = Ts), 1 under a Jacobi master such as Ecos or fmpy.ssp (the plant applies the command of the previous macro step). The observer, the identifier and the measured angle offsets pair each measurement with the command that acted; 0 to 8",
    }
}

impl Coupling {
    /// The command delay, samples (range-checked with the controller settings).
    pub fn command_delay(&self, values: &Values) -> Result<usize, ModelError> {
        let k: i32 = values.get(&self.command_delay)?;
        usize::try_from(k).map_err(|_| {
            ModelError::InvalidParameters(format!(
                "command_delay {k} is negative: it counts samples, 0 to {MAX_COMMAND_DELAY}"
            ))
        })
    }
}

block! {
    /// The rate-limited allocation of issue 13, declared after every older variable so that no
    /// value reference moved. The rate itself is the servo group's `mu_rate_max`.
    pub struct RateLimits {
        turn_weight: Real = parameter("turn_weight", 0.0).min(0.0)
            => "Weight of qp's penalty on angle change (the squared force component across each propeller's previous direction, N^-2 relative to the axis weights); 0 is off",
        turn_limited: Booleans<4> = output("turn_limited")
            => "qp: propeller {i}'s angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn",
    }
}

impl RateLimits {
    /// Writes the outputs (`None`: before the first sample).
    pub fn write(
        &self,
        values: &mut Values,
        output: Option<&ControlOutput>,
    ) -> Result<(), VarError> {
        let limited: [bool; 4] = std::array::from_fn(|i| {
            output.is_some_and(|o| o.allocation.turn_limited.get(i).copied().unwrap_or(false))
        });
        values.set(&self.turn_limited, &limited)
    }
}

block! {
    /// The reconfiguration's parameters added after its first release (the yaw priority, the
    /// correction reserve), declared after every older variable so that no value reference
    /// moved.
    pub struct ReconfigExtras {
        yaw_priority: Real = parameter("reconfigure_yaw_priority", reconfigure_defaults().yaw_priority).min(1.0)
            => "yaw_mode = reconfigure multiplies the allocation weight of Mpsi (w_alloc[4]) by this, so that an unattainable demand still gets the yaw moment that turns the hull to the chosen heading",
        correction_force: Real = parameter("reconfigure_correction_force", reconfigure_defaults().correction_force).unit("N").min(0.0)
            => "yaw_mode = reconfigure counts the steady demand as held at a heading only if the propellers can also add this much force in every horizontal direction (eight probes); 0 turns the reserve off",
    }
}

fn reconfigure_defaults() -> ReconfigureSettings {
    ReconfigureSettings::default()
}

impl Reconfig {
    /// The reconfiguration settings (checked with the rest of the controller settings).
    pub fn settings(&self, values: &Values) -> Result<ReconfigureSettings, VarError> {
        Ok(ReconfigureSettings {
            enter_margin: values.get(&self.enter_margin)?,
            exit_margin: values.get(&self.exit_margin)?,
            heading_rate: values.get(&self.heading_rate)?,
            demand_tau: values.get(&self.demand_tau)?,
            stalemate_time: values.get(&self.stalemate_time)?,
            closing_speed: values.get(&self.closing_speed)?,
            arrival_radius: values.get(&self.arrival_radius)?,
            // The block `ReconfigExtras` holds the last fields.
            ..reconfigure_defaults()
        })
    }

    /// Writes the outputs (`None`: before the first sample).
    pub fn write(
        &self,
        values: &mut Values,
        output: Option<&ControlOutput>,
    ) -> Result<(), VarError> {
        let o = output;
        values.set(
            &self.attainable_margin,
            &o.map_or(0.0, |o| o.attainable_margin.unwrap_or(-1.0)),
        )?;
        values.set(&self.reconfigured, &o.is_some_and(|o| o.reconfigured))?;
        values.set(&self.stalemate, &o.is_some_and(|o| o.stalemate))?;
        values.set(&self.psi_cmd, &o.map_or(0.0, |o| o.psi_cmd))
    }
}

/// The plant parameters as the controller's nominal model (all but the integration step
/// `h_int`, which a controller has no use for).
pub fn nominal_parameters() -> fmi2_export::table::FieldsSpec<Params> {
    plant_io::plant_parameters()
        .without(&["h_int"])
        .note("the controller's nominal model")
}

impl Setpoint {
    /// The setpoint `[x_c y_c z_c psi_c]`.
    pub fn read(&self, values: &Values) -> Result<[f64; 4], VarError> {
        values.get(&self.setpoint)
    }
}

impl Measurements {
    /// The measurement held in `values`.
    pub fn read(&self, values: &Values) -> Result<Measurement, VarError> {
        Ok(Measurement {
            state: plant_io::state_of(values.get(&self.state)?),
            nu_dot: values.get(&self.nu_dot)?,
            mu: values.get(&self.mu)?,
        })
    }
}

impl KnownFaults {
    /// What the controller is told.
    pub fn read(&self, values: &Values) -> Result<[KnownHealth; 4], VarError> {
        let (e, stuck, mu) = (
            values.get(&self.e)?,
            values.get(&self.stuck)?,
            values.get(&self.mu_stuck)?,
        );
        Ok(std::array::from_fn(|i| KnownHealth {
            e: e[i],
            stuck: stuck[i].then_some(mu[i]),
        }))
    }
}

/// The parameters that may change between steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Tunables {
    /// `allocator`.
    pub mode: Mode,
    /// `compensation`.
    pub compensation: Compensation,
    /// `kp ki kd`.
    pub gains: Gains,
    /// `w_alloc`.
    pub weights: [f64; 4],
}

impl Tunables {
    /// The tunables `controller` runs with.
    pub fn of(controller: &Controller) -> Self {
        let s = controller.settings();
        Self {
            mode: s.allocator,
            compensation: s.compensation,
            gains: s.gains,
            weights: s.weights,
        }
    }

    /// Whether `controller` runs with other settings.
    pub fn differ(&self, controller: &Controller) -> bool {
        let s = controller.settings();
        s.allocator != self.mode
            || s.compensation != self.compensation
            || s.gains != self.gains
            || s.weights != self.weights
    }

    /// Brings `controller` to these settings, keeping its memory and its allocator (so its
    /// Clarabel solver); settings already in force are not touched. On error `controller` is
    /// unchanged.
    pub fn apply(&self, controller: &mut Controller) -> Result<(), ModelError> {
        if !self.differ(controller) {
            return Ok(());
        }
        let invalid = |e: control::ControlError| ModelError::InvalidParameters(e.to_string());
        self.gains.validate().map_err(invalid)?;
        if controller.settings().weights != self.weights {
            controller.set_weights(self.weights).map_err(invalid)?;
        }
        controller.set_gains(self.gains).map_err(invalid)?;
        controller.set_mode(self.mode);
        controller.set_compensation(self.compensation);
        Ok(())
    }
}

impl ControlParams {
    /// The tunable parameters.
    pub fn tunables(&self, values: &Values) -> Result<Tunables, VarError> {
        Ok(Tunables {
            mode: values.get(&self.allocator)?,
            compensation: values.get(&self.compensation)?,
            gains: Gains {
                kp: values.get(&self.kp)?,
                ki: values.get(&self.ki)?,
                kd: values.get(&self.kd)?,
            },
            weights: values.get(&self.w_alloc)?,
        })
    }

    /// The controller settings with the nominal model `nominal`, checked.
    pub fn settings(
        &self,
        values: &Values,
        nominal: Params,
        (reconfig, extras): (&Reconfig, &ReconfigExtras),
        rate: &RateLimits,
        command_delay: usize,
    ) -> Result<ControllerSettings, ModelError> {
        let t = self.tunables(values)?;
        let settings = ControllerSettings {
            nominal,
            gains: t.gains,
            observer: ObserverSettings {
                p: values.get(&self.p)?,
                threshold: values.get(&self.threshold)?,
            },
            allocator: t.mode,
            compensation: t.compensation,
            weights: t.weights,
            ts: values.get(&self.ts)?,
            yaw: values.get(&self.yaw_mode)?,
            fault_knowledge: values.get(&self.fault_knowledge)?,
            accel_noise: values.get(&self.accel_noise_assumed)?,
            excitation: ExcitationSettings {
                budget: values.get(&self.excitation_budget)?,
                ..ExcitationSettings::default()
            },
            reconfigure: ReconfigureSettings {
                yaw_priority: values.get(&extras.yaw_priority)?,
                correction_force: values.get(&extras.correction_force)?,
                ..reconfig.settings(values)?
            },
            command_delay,
            turn_weight: values.get(&rate.turn_weight)?,
        };
        settings
            .validate()
            .map_err(|e| ModelError::InvalidParameters(e.to_string()))?;
        Ok(settings)
    }
}

impl ControlOutputs {
    /// Writes a controller output (`None`: before the first sample, all zero and
    /// `alloc_status` = [`STATUS_NO_SAMPLE`]).
    pub fn write(
        &self,
        values: &mut Values,
        output: Option<&ControlOutput>,
    ) -> Result<(), VarError> {
        let Some(o) = output else {
            for h in [
                &self.f_cmd,
                &self.mu_cmd,
                &self.d_hat,
                &self.fault_force,
                &self.pid_force,
                &self.demand,
                &self.dmu_meas,
            ] {
                values.set(h, &[0.0; 4])?;
            }
            values.set(&self.alloc_error, &0.0)?;
            values.set(&self.alloc_status, &STATUS_NO_SAMPLE)?;
            values.set(&self.alloc_iterations, &0)?;
            values.set(&self.saturated, &false)?;
            for h in [
                &self.e_hat,
                &self.mu_stuck_hat,
                &self.d_hat_std,
                &self.e_hat_std,
                &self.stuck_evidence,
            ] {
                values.set(h, &[0.0; 4])?;
            }
            values.set(&self.stuck_hat, &[false; 4])?;
            values.set(&self.wind_hat, &[0.0; 3])?;
            values.set(&self.wind_hat_std, &[0.0; 3])?;
            values.set(&self.solver_builds, &0)?;
            return values.set(&self.sigma_min, &0.0);
        };
        let a = &o.allocation;
        values.set(&self.f_cmd, &o.command.f)?;
        values.set(&self.mu_cmd, &o.command.mu)?;
        values.set(&self.d_hat, &o.d_hat)?;
        values.set(&self.fault_force, &o.D)?;
        values.set(&self.pid_force, &o.U)?;
        values.set(&self.demand, &o.F_des)?;
        values.set(&self.alloc_error, &a.error)?;
        values.set(&self.alloc_status, &status_code(&a.status))?;
        values.set(&self.alloc_iterations, &count(u64::from(a.iterations)))?;
        values.set(&self.saturated, &a.saturated)?;
        values.set(&self.dmu_meas, &o.dmu)?;
        values.set(&self.sigma_min, &o.observer.map_or(0.0, |u| u.sigma_min))?;
        values.set(&self.solver_builds, &count(o.solver_builds))?;
        self.write_estimate(values, &o.estimate)
    }

    /// The fault estimate and its confidence.
    fn write_estimate(&self, values: &mut Values, est: &control::Estimate) -> Result<(), VarError> {
        let c = &est.confidence;
        values.set(&self.e_hat, &est.e_hat)?;
        values.set(&self.stuck_hat, &est.stuck_hat)?;
        values.set(&self.mu_stuck_hat, &est.mu_stuck_hat)?;
        values.set(&self.wind_hat, &est.wind_hat)?;
        values.set(&self.d_hat_std, &c.df_std)?;
        values.set(&self.e_hat_std, &c.e_std)?;
        values.set(&self.wind_hat_std, &c.wind_std)?;
        values.set(&self.stuck_evidence, &c.stuck_evidence)
    }
}

/// A count as an FMI Integer (saturating at `i32::MAX`).
fn count(n: u64) -> i32 {
    i32::try_from(n).unwrap_or(i32::MAX)
}
