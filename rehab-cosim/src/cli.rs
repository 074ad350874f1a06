//! The command line.

use crate::params;
use crate::run::{self, Config, Failure, COUPLINGS};
use std::io::Write;
use std::path::PathBuf;

pub const USAGE: &str = "\
usage: rehab-cosim --controller C.fmu --leg L.fmu [--start T] [--stop S] [--step H]
                   [--coupling gauss-seidel|jacobi] [--set NAME=VALUE ...] [--params FILE ...]
                   [--out run.csv] [--every N]
       rehab-cosim --controller C.fmu --leg L.fmu --list

Couples a controller FMU and a leg FMU that follow the rehab-fmu interface contract, both
FMI 2.0 or both FMI 3.0 (read from each one's fmiVersion), at communication step H (default:
the controller's DefaultExperiment, 0 to 280 s at 1 ms), and prints a one-line JSON summary on
stdout.

  --coupling C      how the two pass values at each communication point t:
                    gauss-seidel (default): the leg's outputs at t go to the controller, it
                      steps, and the leg steps on the command it has just computed;
                    jacobi: both step on the values at t, as OSP libcosim's fixed-step
                      algorithm does: the leg applies each command one step late (over the
                      first step, the controller's outputs after initialization).
  --set NAME=VALUE  set a parameter or input before initialization; NAME may be qualified
                    (controller.a=0.3, leg.scenario=weak); a bare name goes to the FMU that
                    has it, and is an error if both do. Repeatable; later ones win.
  --params FILE     parameters from a TOML file (or JSON if FILE ends in .json):
                    [controller] and [leg] tables, or top-level NAME = VALUE. Applied in
                    order before every --set.
  --out FILE        write the run as CSV: time, the controller's outputs, the leg's (a row
                    at t: the leg's outputs at t, the command the controller computed at t)
  --every N         write every N-th step to the CSV (default 10; 1 writes all)
  --list            list what either FMU lets you set, and exit

Exit status: 0 done, 2 bad input (arguments, FMUs, parameters), 1 the run failed.";

/// What the arguments ask for.
#[derive(Debug, Clone)]
pub enum Command {
    Run(Config),
    List(Config),
    Help,
}

fn number(flag: &str, v: &str) -> Result<f64, Failure> {
    v.trim()
        .parse()
        .map_err(|e| Failure::input(format!("{flag} {v}: {e}")))
}

fn coupling(v: &str) -> Result<crate::master::Coupling, Failure> {
    let v = v.trim();
    COUPLINGS
        .iter()
        .find(|(name, _)| *name == v)
        .map(|(_, c)| *c)
        .ok_or_else(|| {
            Failure::input(format!(
                "--coupling {v}: unknown coupling; the choices are gauss-seidel (the default) \
                 and jacobi"
            ))
        })
}

/// Parse the arguments (without the program name). `--flag value` and `--flag=value` both work.
pub fn parse(args: impl IntoIterator<Item = String>) -> Result<Command, Failure> {
    let mut cfg = Config {
        every: 10,
        ..Config::default()
    };
    let mut controller = None;
    let mut leg = None;
    let mut files: Vec<PathBuf> = Vec::new();
    let mut sets: Vec<String> = Vec::new();
    let mut list = false;
    let mut it = args.into_iter();
    while let Some(arg) = it.next() {
        let (flag, inline) = match arg.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f.to_string(), Some(v.to_string())),
            _ => (arg.clone(), None),
        };
        let mut value = || -> Result<String, Failure> {
            match &inline {
                Some(v) => Ok(v.clone()),
                None => it
                    .next()
                    .ok_or_else(|| Failure::input(format!("{flag} needs a value"))),
            }
        };
        match flag.as_str() {
            "--controller" => controller = Some(PathBuf::from(value()?)),
            "--leg" => leg = Some(PathBuf::from(value()?)),
            "--start" => cfg.start = Some(number("--start", &value()?)?),
            "--stop" => cfg.stop = Some(number("--stop", &value()?)?),
            "--step" => cfg.step = Some(number("--step", &value()?)?),
            "--coupling" => cfg.coupling = coupling(&value()?)?,
            "--set" => sets.push(value()?),
            "--params" => files.push(PathBuf::from(value()?)),
            "--out" => cfg.out = Some(PathBuf::from(value()?)),
            "--every" => {
                let v = value()?;
                cfg.every =
                    v.trim().parse().ok().filter(|n| *n > 0).ok_or_else(|| {
                        Failure::input(format!("--every {v}: need an integer > 0"))
                    })?;
            }
            "--list" => list = true,
            "-h" | "--help" => return Ok(Command::Help),
            other => return Err(Failure::input(format!("unknown argument {other}\n{USAGE}"))),
        }
    }
    cfg.controller =
        controller.ok_or_else(|| Failure::input(format!("--controller is required\n{USAGE}")))?;
    cfg.leg = leg.ok_or_else(|| Failure::input(format!("--leg is required\n{USAGE}")))?;
    for f in &files {
        cfg.assignments
            .extend(params::parse_file(f).map_err(Failure::input)?);
    }
    for s in &sets {
        cfg.assignments
            .push(params::parse_set(s).map_err(Failure::input)?);
    }
    Ok(if list {
        Command::List(cfg)
    } else {
        Command::Run(cfg)
    })
}

/// The whole program: parse, run, print.
pub fn main(args: impl IntoIterator<Item = String>) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    let io = |e: std::io::Error| Failure::run(format!("writing to stdout: {e}"));
    match parse(args)? {
        Command::Help => writeln!(stdout, "{USAGE}").map_err(io),
        Command::List(cfg) => {
            let pair = run::load(&cfg)?;
            let (c, l) = pair.descriptions();
            for line in run::settable_list(c, l) {
                writeln!(stdout, "{line}").map_err(io)?;
            }
            Ok(())
        }
        Command::Run(cfg) => {
            let report = run::run(&cfg)?;
            let json = serde_json::to_string(&report)
                .map_err(|e| Failure::run(format!("writing the summary: {e}")))?;
            writeln!(stdout, "{json}").map_err(io)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::master::Coupling;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn reads_every_flag_in_both_forms() {
        let Command::Run(cfg) = parse(args(
            "--controller c.fmu --leg=l.fmu --stop 30 --step=0.002 --set a=0.3 --set leg.scenario=weak --out r.csv --every 5",
        ))
        .unwrap() else {
            panic!("expected a run")
        };
        assert_eq!(cfg.controller, PathBuf::from("c.fmu"));
        assert_eq!(cfg.leg, PathBuf::from("l.fmu"));
        assert_eq!(
            (cfg.stop, cfg.step, cfg.every),
            (Some(30.0), Some(0.002), 5)
        );
        assert_eq!(cfg.assignments.len(), 2);
        assert_eq!(cfg.assignments[1].name, "scenario");
        assert_eq!(cfg.out, Some(PathBuf::from("r.csv")));
        assert_eq!(cfg.coupling, Coupling::GaussSeidel);
        for (text, want) in [
            ("--coupling jacobi", Coupling::Jacobi),
            ("--coupling=gauss-seidel", Coupling::GaussSeidel),
        ] {
            let Command::Run(cfg) = parse(args(&format!("--controller c --leg l {text}"))).unwrap()
            else {
                panic!("expected a run")
            };
            assert_eq!(cfg.coupling, want, "{text}");
        }
    }

    #[test]
    fn refuses_what_it_cannot_read() {
        let e = parse(args("--controller c --leg l --coupling parallel")).unwrap_err();
        assert_eq!(e.code, 2);
        assert!(
            e.message.contains("--coupling parallel")
                && e.message.contains("gauss-seidel")
                && e.message.contains("jacobi"),
            "{}",
            e.message
        );
        let err = |s: &str| parse(args(s)).unwrap_err();
        assert!(err("--leg l.fmu")
            .message
            .contains("--controller is required"));
        assert!(err("--controller c --leg l --stop soon")
            .message
            .contains("--stop soon"));
        assert!(err("--controller c --leg l --every 0")
            .message
            .contains("> 0"));
        assert!(err("--controller c --leg l --bogus")
            .message
            .contains("--bogus"));
        assert!(err("--controller c --leg l --set a")
            .message
            .contains("NAME=VALUE"));
        assert!(err("--controller c --leg l --stop")
            .message
            .contains("needs a value"));
        assert_eq!(err("--controller c --leg l --stop x").code, 2);
    }
}
