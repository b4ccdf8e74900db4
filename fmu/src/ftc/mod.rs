//! The `AerostatFTC` FMU: the closed loop of Chen et al. (2022), Fig. 8 — the aerostat with its
//! faulty vectored propellers (eq 1-13) and the fault-tolerant controller (eq 18-26) sampled
//! every `Ts` inside each communication step — wrapping [`control::ClosedLoop`].
//!
//! Interface: inputs setpoint `x_c y_c z_c psi_c` (starting at the paper's target
//! P_c(-20, -10, 30, 0)), the plant's fault inputs `fault.df[i] fault.dmu[i] fault.e[i]
//! fault.stuck[i] fault.mu_stuck[i]` (starting fault-free) and `wind_x wind_y wind_z`;
//! parameters: the plant parameters once (plant and the controller's nominal model), the
//! initial state `x0 ... r0`, the controller block of [`crate::controller::table::param`];
//! outputs: the plant's outputs (same names as `Aerostat`) and the controller block of
//! [`crate::controller::table::out`].
//!
//! Timing: inputs set at a communication point act from that point on; the controller samples
//! at the start of the step and at every multiple of `Ts` inside it, its command held in
//! between. After a step the outputs describe its end: the new state, the actuation and
//! acceleration of the command held over the last plant sub-step, and the last controller
//! sample (before the first step the controller outputs are zero with `alloc_status` = -1).
//! No output depends directly on an input.

use control::ClosedLoop;
use plant::{Faults, State};

use crate::aerostat;
use crate::controller::{setpoint_inputs, table};
use crate::description::{ModelDescription, Variable};
use crate::model::{Model, ModelEntry, ModelError, Values};

/// Value references: the table below is built in this order and checks it. The fault, wind,
/// parameter, initial-state and plant-output groups keep the `Aerostat` order, shifted.
pub mod vr {
    use crate::aerostat::vr as plant;

    /// `x_c y_c z_c psi_c`.
    pub const SETPOINT: u32 = 0;
    /// `fault.df[1]`; the `Aerostat` inputs from `fault.df[1]` to `wind_z` follow in its order.
    pub const FAULTS: u32 = 4;
    /// Shift from an `Aerostat` input's value reference to this model's.
    pub const INPUT_SHIFT: u32 = plant::FAULT_DF - FAULTS;
    /// `fault.df[1..4]`.
    pub const FAULT_DF: u32 = plant::FAULT_DF - INPUT_SHIFT;
    /// `fault.dmu[1..4]`.
    pub const FAULT_DMU: u32 = plant::FAULT_DMU - INPUT_SHIFT;
    /// `fault.e[1..4]`.
    pub const FAULT_E: u32 = plant::FAULT_E - INPUT_SHIFT;
    /// `fault.stuck[1..4]`.
    pub const FAULT_STUCK: u32 = plant::FAULT_STUCK - INPUT_SHIFT;
    /// `fault.mu_stuck[1..4]`.
    pub const FAULT_MU_STUCK: u32 = plant::FAULT_MU_STUCK - INPUT_SHIFT;
    /// `wind_x wind_y wind_z`.
    pub const WIND: u32 = plant::WIND - INPUT_SHIFT;
    /// First plant parameter (`m`, all 18 of `Aerostat`).
    pub const PLANT: u32 = plant::PARAMS - INPUT_SHIFT;
    /// `x0 ... r0`.
    pub const STATE0: u32 = plant::STATE0 - INPUT_SHIFT;
    /// First controller parameter (`allocator`).
    pub const CONTROL: u32 = STATE0 + 8;
    /// First plant output (`x`); the `Aerostat` outputs follow in its order.
    pub const PLANT_OUT: u32 = CONTROL + super::table::param::LEN;
    /// Shift from an `Aerostat` output's value reference to this model's (added).
    pub const OUTPUT_SHIFT: u32 = PLANT_OUT - plant::ETA;
    /// First controller output (`f_cmd[1]`).
    pub const OUTPUTS: u32 = PLANT_OUT + (plant::COUNT - plant::ETA);
    /// Number of variables.
    pub const COUNT: u32 = OUTPUTS + super::table::out::LEN;
}

/// Appends a group of variables that must start at value reference `vr`.
fn push_group(vars: &mut Vec<Variable>, vr: u32, group: impl IntoIterator<Item = Variable>) {
    assert_eq!(vars.len(), vr as usize, "group at {vr} out of order");
    vars.extend(group);
}

/// The interface table of the `AerostatFTC` FMU.
pub fn description() -> ModelDescription {
    let plant = aerostat::description();
    let pv = &plant.variables;
    let mut v = Vec::with_capacity(vr::COUNT as usize);
    push_group(&mut v, vr::SETPOINT, setpoint_inputs());
    let plant_inputs = aerostat::vr::FAULT_DF as usize..aerostat::vr::PARAMS as usize;
    push_group(&mut v, vr::FAULTS, pv[plant_inputs].iter().cloned());
    push_group(
        &mut v,
        vr::PLANT,
        table::plant_parameters(true, "plant and the controller's nominal model"),
    );
    let initial_state = aerostat::vr::STATE0 as usize..aerostat::vr::ETA as usize;
    push_group(&mut v, vr::STATE0, pv[initial_state].iter().cloned());
    push_group(&mut v, vr::CONTROL, table::controller_parameters());
    // Inputs act from the next step on: no direct feedthrough.
    let outputs = pv[aerostat::vr::ETA as usize..].iter();
    push_group(
        &mut v,
        vr::PLANT_OUT,
        outputs.map(|var| var.clone().depends_on(vec![])),
    );
    push_group(&mut v, vr::OUTPUTS, table::controller_outputs(&|_| vec![]));
    assert_eq!(v.len(), vr::COUNT as usize, "variable count");

    ModelDescription {
        model_name: "AerostatFTC",
        model_identifier: "AerostatFTC",
        description: "Fault-tolerant tracking control of the multi-vectored-propeller aerostat \
                      (Chen et al. 2022), closed loop: plant with faulty propellers, thrust-offset \
                      observer, PID, compensation and pinv or Clarabel allocation sampled every Ts; \
                      the default experiment is the paper's 200 s tracking run",
        units: table::units(),
        enumerations: table::enumerations(),
        default_experiment: table::PAPER_EXPERIMENT,
        variables: v,
    }
}

fn faults(values: &Values) -> Faults {
    aerostat::faults_at(
        values,
        aerostat::FaultRefs {
            df: vr::FAULT_DF,
            dmu: vr::FAULT_DMU,
            e: vr::FAULT_E,
            stuck: vr::FAULT_STUCK,
            mu_stuck: vr::FAULT_MU_STUCK,
        },
    )
}

fn write_outputs(cl: &ClosedLoop, values: &mut Values) {
    let at = |plant_vr: u32| plant_vr + vr::OUTPUT_SHIFT;
    let s = cl.plant().state();
    let a = cl.actuation();
    values.set_reals(at(aerostat::vr::ETA), &s.eta);
    values.set_reals(at(aerostat::vr::NU), &s.nu);
    values.set_reals(at(aerostat::vr::NU_DOT), &cl.measurement().nu_dot);
    values.set_reals(at(aerostat::vr::F), &a.f);
    values.set_reals(at(aerostat::vr::MU), &a.mu);
    values.set_reals(at(aerostat::vr::F_H), &a.f_h);
    values.set_reals(at(aerostat::vr::F_V), &a.f_v);
    values.set_reals(at(aerostat::vr::FORCES), &a.forces);
    values.set_reals(at(aerostat::vr::DF_H), &a.df_h);
    values.set_reals(at(aerostat::vr::DF_V), &a.df_v);
    values.set_reals(at(aerostat::vr::DFORCES), &a.fault_forces);
    table::write_outputs(values, vr::OUTPUTS, cl.last_output());
}

fn build(values: &Values) -> Result<ClosedLoop, ModelError> {
    let params = table::read_params(values, vr::PLANT, true);
    let settings = table::read_settings(values, vr::CONTROL, params.clone())?;
    let s: [f64; 8] = values.reals(vr::STATE0);
    let initial = State {
        eta: [s[0], s[1], s[2], s[3]],
        nu: [s[4], s[5], s[6], s[7]],
    };
    ClosedLoop::new(params, initial, settings)
        .map_err(|e| ModelError::InvalidParameters(e.to_string()))
}

/// The `AerostatFTC` model: `None` until initialised.
#[derive(Default)]
pub struct FtcModel {
    cl: Option<ClosedLoop>,
}

impl Model for FtcModel {
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let cl = build(values)?;
        // An absurd but finite initial state (say u0 = 1e300 m/s) overflows the drag of the
        // initial acceleration; refuse it rather than show it (steps check their own result).
        let nu_dot = cl.measurement().nu_dot;
        if let Some(k) = nu_dot.iter().position(|x| !x.is_finite()) {
            let name = ["udot", "vdot", "wdot", "rdot"][k];
            return Err(ModelError::InvalidParameters(format!(
                "the initial state makes output `{name}` = {}, not finite",
                nu_dot[k]
            )));
        }
        write_outputs(&cl, values);
        self.cl = Some(cl);
        Ok(())
    }

    fn update_outputs(&mut self, _values: &mut Values) -> Result<(), ModelError> {
        // No output depends directly on an input or a tunable parameter: the outputs written
        // by the last step (or restored with the state) stay valid.
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, _time: f64, step: f64) -> Result<(), ModelError> {
        let cl = self
            .cl
            .as_mut()
            .ok_or_else(|| ModelError::StepFailed("the model is not initialised".into()))?;
        let setpoint = values.reals(vr::SETPOINT);
        let (f, w) = (faults(values), values.reals(vr::WIND));
        let tunables = table::Tunables::read(values, vr::CONTROL)?;
        let fail = |e: control::ControlError| ModelError::StepFailed(e.to_string());
        if tunables.differ(cl.controller()) {
            // Retuned: work on a copy so that a refused step changes nothing.
            let mut work = cl.clone();
            tunables.apply(work.controller_mut())?;
            work.advance(&setpoint, &f, &w, step).map_err(fail)?;
            *cl = work;
        } else {
            // `advance` changes nothing when it refuses.
            cl.advance(&setpoint, &f, &w, step).map_err(fail)?;
        }
        write_outputs(cl, values);
        Ok(())
    }

    fn save_internal(&self) -> Vec<u8> {
        match &self.cl {
            None => vec![0],
            Some(cl) => {
                let mut bytes = vec![1];
                // Serialising plain numbers and options into a Vec cannot fail.
                bytes.extend(serde_json::to_vec(&cl.memory()).unwrap_or_default());
                bytes
            }
        }
    }

    fn restore_internal(&mut self, values: &Values, bytes: &[u8]) -> Result<(), ModelError> {
        let bad = |why: String| ModelError::InvalidState(format!("the closed-loop part {why}"));
        match bytes.split_first() {
            Some((0, [])) => {
                self.cl = None;
                Ok(())
            }
            Some((1, rest)) => {
                let memory = serde_json::from_slice(rest)
                    .map_err(|e| bad(format!("does not decode: {e}")))?;
                let mut cl = build(values).map_err(|e| bad(e.to_string()))?;
                cl.restore_memory(&memory).map_err(|e| bad(e.to_string()))?;
                self.cl = Some(cl);
                Ok(())
            }
            _ => Err(bad("is malformed".into())),
        }
    }
}

fn create() -> Box<dyn Model> {
    Box::new(FtcModel::default())
}

/// The registry entry of the `AerostatFTC` FMU.
pub const ENTRY: ModelEntry = ModelEntry {
    description,
    create,
};
