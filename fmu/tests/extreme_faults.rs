//! Extreme faults and long runs through the `AerostatFTC` FMU (instance API, in-process).
//!
//! Invariants: with a dead propeller (e = 1), two or four propellers stuck, or thrust offsets
//! beyond f_max (df = +30 N and -30 N), for both allocators and every compensation, every step
//! succeeds, every Real output stays finite and the commands stay within [0, f_max] x (-pi, pi];
//! an offset the propellers cannot cancel (+30 N: at least 30 N whatever the command, eq 10)
//! is reported as `saturated`. (The soak, a long run under a changing schedule, is
//! `tools/tests/soak.rs`.)

use std::f64::consts::PI;

use fmi2_export::description::{Causality, VarType};
use fmi2_export::instance::{Fmi2Status, Instance, LogSink};

struct Quiet;

impl LogSink for Quiet {
    fn log(&self, _status: Fmi2Status, _category: &str, _message: &str) {}
}

fn ftc(allocator: i32, compensation: i32) -> Instance {
    let entry = fmu::model("AerostatFTC").unwrap();
    let mut inst = Instance::new("extreme", entry, false, Box::new(Quiet));
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let a = inst.description().value_reference("allocator").unwrap();
    let c = inst.description().value_reference("compensation").unwrap();
    inst.set_integer(&[a, c], &[allocator, compensation])
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

fn vr(inst: &Instance, name: &str) -> u32 {
    inst.description().value_reference(name).unwrap()
}

/// (name, value) per propeller: e, df, stuck, mu_stuck.
#[derive(Clone, Copy)]
struct Fault {
    e: f64,
    df: f64,
    stuck: Option<f64>,
}

const OK: Fault = Fault {
    e: 0.0,
    df: 0.0,
    stuck: None,
};

fn apply(inst: &mut Instance, faults: &[Fault; 4]) {
    for (i, f) in faults.iter().enumerate() {
        let n = i + 1;
        let e = vr(inst, &format!("fault.e[{n}]"));
        let df = vr(inst, &format!("fault.df[{n}]"));
        let ms = vr(inst, &format!("fault.mu_stuck[{n}]"));
        let st = vr(inst, &format!("fault.stuck[{n}]"));
        inst.set_real(&[e, df, ms], &[f.e, f.df, f.stuck.unwrap_or(0.0)])
            .unwrap();
        inst.set_boolean(&[st], &[f.stuck.is_some()]).unwrap();
    }
}

fn real_outputs(inst: &Instance) -> Vec<(u32, String)> {
    inst.description()
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output && v.kind == VarType::Real)
        .map(|(k, v)| (k as u32, v.name.clone()))
        .collect()
}

#[test]
fn extreme_faults_keep_the_fmu_closed_loop_finite_and_feasible() {
    let dead = Fault { e: 1.0, ..OK };
    let stuck0 = Fault {
        stuck: Some(0.0),
        ..OK
    };
    let plus = Fault { df: 30.0, ..OK };
    let minus = Fault { df: -30.0, ..OK };
    let cases: [(&str, [Fault; 4]); 4] = [
        ("dead #1", [dead, OK, OK, OK]),
        ("stuck #1 #2 at 0", [stuck0, stuck0, OK, OK]),
        ("all stuck at 0", [stuck0; 4]),
        ("df +30 -30", [plus, minus, OK, OK]),
    ];
    // 3 s each (the first seconds toward the paper's target saturate every propeller):
    // 2 allocators x 3 compensations x 4 cases x 300 steps.
    for allocator in [1, 2] {
        for compensation in [1, 2, 3] {
            for (name, faults) in &cases {
                let what = format!("{name}, allocator {allocator}, compensation {compensation}");
                let mut inst = ftc(allocator, compensation);
                apply(&mut inst, faults);
                let outputs = real_outputs(&inst);
                let vrs: Vec<u32> = outputs.iter().map(|o| o.0).collect();
                let mut values = vec![0.0; vrs.len()];
                let idx = |n: &str| outputs.iter().position(|o| o.1 == n).unwrap();
                let f_cmd: Vec<usize> = (1..=4).map(|i| idx(&format!("f_cmd[{i}]"))).collect();
                let mu_cmd: Vec<usize> = (1..=4).map(|i| idx(&format!("mu_cmd[{i}]"))).collect();
                let sat = vr(&inst, "saturated");
                let mut saturated_steps = 0;
                for k in 0..300 {
                    let t = inst.time();
                    inst.do_step(t, 0.01)
                        .unwrap_or_else(|e| panic!("{what}: step {k}: {}", e.message));
                    inst.get_real(&vrs, &mut values).unwrap();
                    for (j, x) in values.iter().enumerate() {
                        assert!(x.is_finite(), "{what}: step {k}: `{}` = {x}", outputs[j].1);
                    }
                    for i in 0..4 {
                        let (f, mu) = (values[f_cmd[i]], values[mu_cmd[i]]);
                        assert!((0.0..=20.0).contains(&f), "{what}: f_cmd[{i}] = {f}");
                        assert!(mu > -PI && mu <= PI, "{what}: mu_cmd[{i}] = {mu}");
                    }
                    let mut s = [false];
                    inst.get_boolean(&[sat], &mut s).unwrap();
                    saturated_steps += usize::from(s[0]);
                }
                // The paper's first demand, M kp e ~ (166, 83, 167) N, exceeds 4 x 20 N, so a
                // run must report saturation, except when all four are stuck pushing up and
                // the allocator is told (compensation 3): the downward, horizontal and yaw
                // demand then has no component along any half-line, every thrust is 0 and
                // no limit binds (the residual is geometric, not a saturation).
                let all_stuck_told = name.starts_with("all stuck") && compensation == 3;
                assert!(
                    saturated_steps > 0 || all_stuck_told,
                    "{what}: never saturated"
                );
            }
        }
    }
}
