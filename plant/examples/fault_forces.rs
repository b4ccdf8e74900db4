//! Fault forces of the paper's Fig. 3-7 conditions (Chen et al. 2022, section 3): the exact
//! actuator (eq 10, 12) beside the paper's linearised forms (eq 5-8, 11, 13), per propeller
//! (indirect, Fig. 4 and 6) and through T (direct, Fig. 5 and 7).
//!
//! Run with `cargo run -p plant --example fault_forces`.

use std::f64::consts::{FRAC_PI_2, PI};

use plant::{actuate, direct_forces, linearised, Command, Faults, Params, PropellerFault};

/// One condition of Fig. 3-7: a fault on propeller 1, and the paper equation that linearises it.
struct Case {
    title: &'static str,
    equation: &'static str,
    fault: PropellerFault,
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            title: "(1) thrust offset df_1 = 10 N",
            equation: "eq 5",
            fault: PropellerFault::thrust_offset(10.0),
        },
        Case {
            title: "(2) angle offset dmu_1 = pi/18 (10 deg)",
            equation: "eq 6",
            fault: PropellerFault::angle_offset(PI / 18.0),
        },
        Case {
            title: "(3) angle stuck mu_10 = pi/6 (30 deg)",
            equation: "eq 7",
            fault: PropellerFault::angle_stuck(PI / 6.0),
        },
        Case {
            title: "(4) efficiency loss e_1 = 0.2",
            equation: "eq 8",
            fault: PropellerFault::efficiency_loss(0.2),
        },
        Case {
            title: "(5) combined, not stuck: df_1 = 10 N, dmu_1 = pi/18, e_1 = 0.2",
            equation: "eq 11",
            fault: PropellerFault {
                df: 10.0,
                dmu: PI / 18.0,
                e: 0.2,
                stuck: false,
                mu_stuck: 0.0,
            },
        },
        Case {
            title: "(6) combined, stuck: df_1 = 10 N, e_1 = 0.2, mu_10 = pi/6",
            equation: "eq 13",
            fault: PropellerFault {
                df: 10.0,
                dmu: 0.0,
                e: 0.2,
                stuck: true,
                mu_stuck: PI / 6.0,
            },
        },
    ]
}

/// The paper's linearised form of a case's fault on one propeller, by its own equation; a
/// healthy propeller goes through the general form, which gives zero (eq 7 applied to a
/// propeller that is not stuck would compare it with a stuck angle of 0).
fn paper_form(equation: &str, f: f64, mu: f64, fault: &PropellerFault) -> (f64, f64) {
    if *fault == PropellerFault::default() {
        return linearised::fault(f, mu, fault);
    }
    match equation {
        "eq 5" => linearised::thrust_offset(f, mu, fault.df),
        "eq 6" => linearised::angle_offset(f, mu, fault.dmu),
        "eq 7" => linearised::angle_stuck(f, mu, fault.mu_stuck),
        "eq 8" => linearised::efficiency_loss(f, mu, fault.e),
        _ => linearised::fault(f, mu, fault),
    }
}

/// Prints `-0.0000` as `0.0000`, so exact zeros and rounding noise read alike.
fn num(x: f64) -> String {
    let s = format!("{x:12.4}");
    if s.trim() == "-0.0000" {
        format!("{:12.4}", 0.0)
    } else {
        s
    }
}

fn row(name: &str, unit: &str, exact: f64, lin: f64) {
    println!(
        "  {name:<7}{unit:<6}{}{}{}",
        num(exact),
        num(lin),
        num(exact - lin)
    );
}

/// The exact and linearised fault forces of one case, propeller by propeller and through T.
fn print_case(case: &Case, cmd: &Command, params: &Params) {
    let mut faults = Faults::default();
    faults[0] = case.fault;
    let a = actuate(cmd, &faults, params);
    let mut lin_h = [0.0; 4];
    let mut lin_v = [0.0; 4];
    for i in 0..4 {
        (lin_h[i], lin_v[i]) = paper_form(case.equation, cmd.f[i], cmd.mu[i], &faults[i]);
    }
    let lin_direct = direct_forces(params.rp, &lin_h, &lin_v);
    println!();
    println!("{}   [linearised: {}]", case.title, case.equation);
    println!(
        "  propeller 1 actual: thrust {:.4} N, angle {:.4} rad ({:.2} deg)",
        a.f[0],
        a.mu[0],
        a.mu[0].to_degrees()
    );
    let header = |what: &str| {
        println!(
            "  {what:<13}{:>12}{:>12}{:>12}",
            "exact", "linearised", "difference"
        )
    };
    header("indirect");
    for (i, (exact, lin)) in a.df_h.iter().zip(&lin_h).enumerate() {
        row(&format!("dfH{}", i + 1), "[N]", *exact, *lin);
    }
    for (i, (exact, lin)) in a.df_v.iter().zip(&lin_v).enumerate() {
        row(&format!("dfV{}", i + 1), "[N]", *exact, *lin);
    }
    header("direct");
    let names = [
        ("dFx", "[N]"),
        ("dFy", "[N]"),
        ("dFz", "[N]"),
        ("dMpsi", "[N m]"),
    ];
    for (j, (name, unit)) in names.iter().enumerate() {
        row(name, unit, a.fault_forces[j], lin_direct[j]);
    }
}

/// How far eq 6 holds: the angle offset of propeller 1 growing from 1 to 90 degrees.
fn print_angle_sweep(cmd: &Command, params: &Params) {
    println!();
    println!("angle offset dmu_1 at the same condition: exact against eq 6, propeller 1 [N]");
    println!(
        "  {:>8}{:>12}{:>12}{:>12}{:>12}",
        "dmu[deg]", "dfH1 exact", "dfH1 eq 6", "dfV1 exact", "dfV1 eq 6"
    );
    for deg in [1.0, 5.0, 10.0, 30.0, 60.0, 90.0] {
        let fault = PropellerFault::angle_offset(f64::to_radians(deg));
        let mut faults = Faults::default();
        faults[0] = fault;
        let a = actuate(cmd, &faults, params);
        let (lh, lv) = linearised::angle_offset(cmd.f[0], cmd.mu[0], fault.dmu);
        println!(
            "  {deg:>8.0}{}{}{}{}",
            num(a.df_h[0]),
            num(lh),
            num(a.df_v[0]),
            num(lv)
        );
    }
}

fn main() {
    let params = Params::default();
    let cmd = Command {
        f: [20.0; 4],
        mu: [FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2],
    };
    let nominal = actuate(&cmd, &Faults::default(), &params);
    println!("Fault forces at the Fig. 3-7 condition of Chen et al. (2022), section 3");
    println!("command: f_i = 20 N, mu = (pi/2, pi/2, -pi/2, -pi/2); faults on propeller 1 only");
    println!(
        "Rp = {} m; fault force = actual - nominal (eq 9)",
        params.rp
    );
    println!(
        "nominal direct force [Fx Fy Fz Mpsi] = [{} {} {} {} ] (2 sqrt2 f along x)",
        num(nominal.forces[0]),
        num(nominal.forces[1]),
        num(nominal.forces[2]),
        num(nominal.forces[3])
    );
    println!("exact = actuator with faults (eq 10, 12; thrust never reverses);");
    println!("linearised = the paper's first-order form named in each title.");
    for case in cases() {
        print_case(&case, &cmd, &params);
    }
    print_angle_sweep(&cmd, &params);
}
