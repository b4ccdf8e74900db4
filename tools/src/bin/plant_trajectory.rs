//! The plant crate's own trajectory for an input schedule, without the FMU: the reference the
//! fmpy harness compares the FMU against (`tests/test_aerostat_fmpy.py`).
//!
//! Usage: `plant_trajectory SCHEDULE.csv STEP STOP > trajectory.csv`
//!
//! `SCHEDULE.csv` has a header `time,<input>,...` with FMU input names (`f_cmd[1]`,
//! `fault.stuck[2]` as 0/1, `wind_x`, ...; unlisted inputs are 0) and rows sorted by time; at
//! time t the inputs are those of the last row with time <= t (a repeated time is a step
//! change, as in fmpy's input tables). The plant is stepped like fmpy's co-simulation loop:
//! communication points `k * STEP`, step sizes their differences, inputs held over each step.
//! Output: `time,x,y,z,psi,u,v,w,r,udot,vdot,wdot,rdot`, one row per communication point.

use std::process::ExitCode;

use plant::{actuate, Aerostat, Command, Faults, Params, State};

/// Relative tolerance for "same time", as fmpy's `isclose` treats event times.
const TIME_TOL: f64 = 1e-9;

struct Inputs {
    cmd: Command,
    faults: Faults,
    wind: [f64; 3],
}

fn apply(name: &str, value: f64, inp: &mut Inputs) -> Result<(), String> {
    if let Some(axis) = name.strip_prefix("wind_") {
        let k = ["x", "y", "z"].iter().position(|a| *a == axis);
        let k = k.ok_or_else(|| format!("unknown input `{name}`"))?;
        inp.wind[k] = value;
        return Ok(());
    }
    let (base, rest) = name
        .split_once('[')
        .ok_or_else(|| format!("unknown input `{name}`"))?;
    let i: usize = rest
        .trim_end_matches(']')
        .parse()
        .map_err(|_| format!("bad index in `{name}`"))?;
    if !(1..=4).contains(&i) {
        return Err(format!("index out of 1..4 in `{name}`"));
    }
    let i = i - 1;
    match base {
        "f_cmd" => inp.cmd.f[i] = value,
        "mu_cmd" => inp.cmd.mu[i] = value,
        "fault.df" => inp.faults[i].df = value,
        "fault.dmu" => inp.faults[i].dmu = value,
        "fault.e" => inp.faults[i].e = value,
        "fault.stuck" => inp.faults[i].stuck = value != 0.0,
        "fault.mu_stuck" => inp.faults[i].mu_stuck = value,
        _ => return Err(format!("unknown input `{name}`")),
    }
    Ok(())
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [path, step, stop] = args.as_slice() else {
        return Err("usage: plant_trajectory SCHEDULE.csv STEP STOP".into());
    };
    let step: f64 = step.parse().map_err(|_| "STEP is not a number")?;
    let stop: f64 = stop.parse().map_err(|_| "STOP is not a number")?;
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or("empty schedule")?.split(',').collect();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let row: Result<Vec<f64>, _> = line.split(',').map(|s| s.trim().parse::<f64>()).collect();
        rows.push(row.map_err(|_| format!("bad row `{line}`"))?);
    }
    let inputs_at = |t: f64| -> Result<Inputs, String> {
        let mut inp = Inputs {
            cmd: Command::default(),
            faults: Faults::default(),
            wind: [0.0; 3],
        };
        let tol = TIME_TOL * t.abs().max(1.0);
        if let Some(row) = rows.iter().rev().find(|r| r[0] <= t + tol).or(rows.first()) {
            for (name, &v) in header.iter().zip(row).skip(1) {
                apply(name, v, &mut inp)?;
            }
        }
        Ok(inp)
    };

    let mut plant =
        Aerostat::new(Params::default(), State::default()).map_err(|e| e.to_string())?;
    let print = |t: f64, plant: &Aerostat, inp: &Inputs| {
        let act = actuate(&inp.cmd, &inp.faults, plant.params());
        let acc = plant.acceleration(&act, &inp.wind);
        let s = plant.state();
        let cols: Vec<String> = std::iter::once(t)
            .chain(s.eta)
            .chain(s.nu)
            .chain(acc)
            .map(|x| format!("{x:e}"))
            .collect();
        println!("{}", cols.join(","));
    };
    println!("time,x,y,z,psi,u,v,w,r,udot,vdot,wdot,rdot");
    let mut t = 0.0;
    print(t, &plant, &inputs_at(t)?);
    let mut n: u64 = 0;
    while !(t > stop || (t - stop).abs() <= TIME_TOL * stop.abs().max(1.0)) {
        let next = (n + 1) as f64 * step;
        let inp = inputs_at(t)?;
        plant
            .step(&inp.cmd, &inp.faults, &inp.wind, next - t)
            .map_err(|e| e.to_string())?;
        t = next;
        n += 1;
        // Outputs at the end of a step reflect the inputs held during it.
        print(t, &plant, &inp);
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("plant_trajectory: {e}");
            ExitCode::FAILURE
        }
    }
}
