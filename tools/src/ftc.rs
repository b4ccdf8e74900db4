//! `AerostatFTC` in-process through the layer's instance API (the code the shared library
//! serves), driven by name: a small master for tests and tools that set faults, wind and
//! setpoints and read outputs as a user of the FMU would.

use std::collections::HashMap;

use fmi2_export::description::{Causality, Value, VarType};
use fmi2_export::instance::{Fmi2Status, Instance, LogSink};
use plant::Faults;

struct Quiet;

impl LogSink for Quiet {
    fn log(&self, status: Fmi2Status, _category: &str, message: &str) {
        if status >= Fmi2Status::Warning {
            eprintln!("FMU: {message}");
        }
    }
}

/// A parameter or input value by name: a Real, Integer, Boolean, or an Enumeration item name.
#[derive(Debug, Clone, PartialEq)]
pub enum Setting {
    /// A Real.
    Real(f64),
    /// An Integer.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
    /// An Enumeration item, by name.
    Item(&'static str),
}

/// An initialised `AerostatFTC` instance, stepped at `step` seconds.
pub struct Ftc {
    inst: Instance,
    vrs: HashMap<String, (u32, VarType)>,
    step: f64,
}

impl Ftc {
    /// An instance with `settings` applied before initialisation, stepped every `step` s.
    pub fn new(settings: &[(&str, Setting)], step: f64) -> Result<Self, String> {
        let entry = fmu::model("AerostatFTC").ok_or("no AerostatFTC model")?;
        let mut inst = Instance::new("ftc", entry, false, Box::new(Quiet));
        let vrs = inst
            .description()
            .variables
            .iter()
            .enumerate()
            .map(|(k, v)| (v.name.clone(), (k as u32, v.kind)))
            .collect();
        inst.setup_experiment(0.0, None).map_err(|e| e.message)?;
        inst.enter_initialization_mode().map_err(|e| e.message)?;
        let mut ftc = Self { inst, vrs, step };
        for (name, value) in settings {
            ftc.set(name, value)?;
        }
        ftc.inst.exit_initialization_mode().map_err(|e| e.message)?;
        Ok(ftc)
    }

    fn vr(&self, name: &str) -> Result<(u32, VarType), String> {
        self.vrs
            .get(name)
            .copied()
            .ok_or(format!("AerostatFTC has no variable `{name}`"))
    }

    /// Sets a variable by name.
    pub fn set(&mut self, name: &str, value: &Setting) -> Result<(), String> {
        let (vr, kind) = self.vr(name)?;
        let refused = |e: fmi2_export::Refusal| format!("{name}: {}", e.message);
        match (value, kind) {
            (Setting::Real(x), _) => self.inst.set_real(&[vr], &[*x]).map_err(refused),
            (Setting::Integer(k), _) => self.inst.set_integer(&[vr], &[*k]).map_err(refused),
            (Setting::Boolean(b), _) => self.inst.set_boolean(&[vr], &[*b]).map_err(refused),
            (Setting::Item(item), VarType::Enumeration(t)) => {
                let e = self
                    .inst
                    .description()
                    .enumerations
                    .iter()
                    .find(|e| e.name == t);
                let k = e
                    .and_then(|e| e.items.iter().position(|i| i.0 == *item))
                    .ok_or(format!("`{item}` is not an item of `{name}`"))?;
                self.inst
                    .set_integer(&[vr], &[k as i32 + 1])
                    .map_err(refused)
            }
            (Setting::Item(_), _) => Err(format!("`{name}` is not an Enumeration")),
        }
    }

    /// Sets a fault set (`fault.*` inputs).
    pub fn set_faults(&mut self, faults: &Faults) -> Result<(), String> {
        for (i, p) in faults.iter().enumerate() {
            let n = i + 1;
            self.set(&format!("fault.df[{n}]"), &Setting::Real(p.df))?;
            self.set(&format!("fault.dmu[{n}]"), &Setting::Real(p.dmu))?;
            self.set(&format!("fault.e[{n}]"), &Setting::Real(p.e))?;
            self.set(&format!("fault.stuck[{n}]"), &Setting::Boolean(p.stuck))?;
            self.set(&format!("fault.mu_stuck[{n}]"), &Setting::Real(p.mu_stuck))?;
        }
        Ok(())
    }

    /// Sets the wind `wind_x wind_y wind_z`.
    pub fn set_wind(&mut self, wind: &[f64; 3]) -> Result<(), String> {
        for (axis, w) in ["x", "y", "z"].iter().zip(wind) {
            self.set(&format!("wind_{axis}"), &Setting::Real(*w))?;
        }
        Ok(())
    }

    /// Sets the setpoint `x_c y_c z_c psi_c`.
    pub fn set_setpoint(&mut self, setpoint: &[f64; 4]) -> Result<(), String> {
        for (name, x) in ["x_c", "y_c", "z_c", "psi_c"].iter().zip(setpoint) {
            self.set(name, &Setting::Real(*x))?;
        }
        Ok(())
    }

    /// One communication step.
    pub fn step(&mut self) -> Result<(), String> {
        let t = self.inst.time();
        self.inst
            .do_step(t, self.step)
            .map_err(|e| format!("step at {t} s: {}", e.message))
    }

    /// The instance's time, s.
    pub fn time(&self) -> f64 {
        self.inst.time()
    }

    /// A Real output (or any Real variable) by name.
    pub fn real(&mut self, name: &str) -> Result<f64, String> {
        let (vr, _) = self.vr(name)?;
        let mut x = [0.0];
        self.inst.get_real(&[vr], &mut x).map_err(|e| e.message)?;
        Ok(x[0])
    }

    /// The Reals `name[1]` ... `name[N]`.
    pub fn reals<const N: usize>(&mut self, name: &str) -> Result<[f64; N], String> {
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.real(&format!("{name}[{}]", i + 1))?;
        }
        Ok(out)
    }

    /// A Boolean output by name.
    pub fn boolean(&mut self, name: &str) -> Result<bool, String> {
        let (vr, _) = self.vr(name)?;
        let mut x = [false];
        self.inst
            .get_boolean(&[vr], &mut x)
            .map_err(|e| e.message)?;
        Ok(x[0])
    }

    /// The Booleans `name[1]` ... `name[4]`.
    pub fn booleans(&mut self, name: &str) -> Result<[bool; 4], String> {
        let mut out = [false; 4];
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.boolean(&format!("{name}[{}]", i + 1))?;
        }
        Ok(out)
    }

    /// The position error to `setpoint`, m.
    pub fn position_error(&mut self, setpoint: &[f64; 4]) -> Result<f64, String> {
        let p = [self.real("x")?, self.real("y")?, self.real("z")?];
        Ok((0..3)
            .map(|j| (p[j] - setpoint[j]).powi(2))
            .sum::<f64>()
            .sqrt())
    }

    /// Every Real output, for a finiteness check: (name, value).
    pub fn real_outputs(&mut self) -> Result<Vec<(String, f64)>, String> {
        let (vrs, names): (Vec<u32>, Vec<&str>) = self
            .inst
            .description()
            .variables_of(Causality::Output, VarType::Real)
            .into_iter()
            .unzip();
        let mut values = vec![0.0; vrs.len()];
        self.inst
            .get_real(&vrs, &mut values)
            .map_err(|e| e.message)?;
        Ok(names.into_iter().map(String::from).zip(values).collect())
    }

    /// The saved state.
    pub fn save(&self) -> Result<Vec<u8>, String> {
        self.inst.save_state().map_err(|e| e.message)
    }

    /// Restores a saved state.
    pub fn restore(&mut self, blob: &[u8]) -> Result<(), String> {
        self.inst.restore_state(blob).map_err(|e| e.message)
    }

    /// An Integer output or parameter by name (an Enumeration's item number too).
    pub fn integer(&mut self, name: &str) -> Result<i32, String> {
        let (vr, _) = self.vr(name)?;
        let mut x = [0];
        self.inst
            .get_integer(&[vr], &mut x)
            .map_err(|e| e.message)?;
        Ok(x[0])
    }

    /// A value of any type, as the layer stores it.
    pub fn value(&mut self, name: &str) -> Result<Value, String> {
        let (_, kind) = self.vr(name)?;
        Ok(match kind {
            VarType::Real => Value::Real(self.real(name)?),
            VarType::Boolean => Value::Boolean(self.boolean(name)?),
            _ => Value::Integer(self.integer(name)?),
        })
    }
}
