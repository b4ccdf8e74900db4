//! A whole FMU in about 30 lines: Dahlquist's test equation x' = k x (the Reference FMUs' first
//! model), solved exactly over each step. As a `cdylib` beside its `TABLE.info.xml` this is an
//! FMI 2.0 co-simulation FMU; here `main` runs it in-process through the C API it exports.
use fmi2_export::prelude::*;
use std::sync::LazyLock;

block! {
    /// The variables of `Dahlquist`.
    pub struct Vars {
        k: Real = tunable("k", -1.0).unit("1/s") => "Rate constant",
        x0: Real = parameter("x0", 1.0) => "Initial value of x",
        x: Real = output("x") => "The state x",
    }
}

static TABLE: LazyLock<Table<Vars>> = LazyLock::new(|| {
    Table::built(
        Header::new("Dahlquist", "x' = k x").unit("1/s", [0, 0, -1, 0]),
        |t| t.block(),
    )
});

struct Dahlquist;

impl Model for Dahlquist {
    fn initialize(&mut self, v: &mut Values) -> Result<(), ModelError> {
        Ok(v.set(&TABLE.vars.x, &v.get(&TABLE.vars.x0)?)?)
    }
    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64) -> Result<(), ModelError> {
        // The state x is a variable, so the layer saves and restores it with the others.
        let x = v.get(&TABLE.vars.x)? * (v.get(&TABLE.vars.k)? * h).exp();
        Ok(v.set(&TABLE.vars.x, &x)?)
    }
}

/// The models this library serves.
pub const MODELS: &[ModelEntry] = &[ModelEntry {
    info: || &TABLE.info,
    create: || Box::new(Dahlquist),
}];
fmi2_export::export_fmi2!(crate::MODELS);

fn main() {
    use fmi2_export::Instance;
    struct Print;
    impl fmi2_export::LogSink for Print {
        fn log(&self, _: fmi2_export::Fmi2Status, _: &str, message: &str) {
            eprintln!("{message}");
        }
    }
    let mut i = Instance::new("d", MODELS[0], false, Box::new(Print));
    let ok = |r: Result<(), fmi2_export::Refusal>| r.map_err(|e| e.message);
    let mut run = || -> Result<f64, String> {
        ok(i.enter_initialization_mode())?;
        ok(i.exit_initialization_mode())?;
        for k in 0..100 {
            ok(i.do_step(f64::from(k) * 0.01, 0.01))?;
        }
        let mut x = [0.0];
        ok(i.get_real(&[TABLE.vars.x.vr()], &mut x))?;
        Ok(x[0])
    };
    match run() {
        Ok(x) => println!(
            "x(1) = {x:.12} (exact e^-1 = {:.12})\n{}",
            (-1f64).exp(),
            TABLE.info.xml
        ),
        Err(e) => eprintln!("dahlquist: {e}"),
    }
}
