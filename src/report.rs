//! What a run shows a person: the mode timeline, the per-cycle table, and the CSV of every
//! contract output (the interface contract's names). Used by the in-process simulator and by the co-simulation
//! of the packaged FMUs, so both print the same thing.

use crate::controller::modes::Mode;
use std::io::{self, Write};

/// The CSV columns: `time`, the controller's contract outputs, the leg's, then diagnostics.
pub const COLUMNS: [&str; 32] = [
    "time",
    "tau1",
    "tau2",
    "q_des1",
    "q_des2",
    "dq_des1",
    "dq_des2",
    "alpha",
    "beta",
    "mode",
    "cycle",
    "r_par",
    "r_ort",
    "eta",
    "gamma",
    "e_norm",
    "q1",
    "q2",
    "dq1",
    "dq2",
    "Fh_x",
    "Fh_y",
    "x",
    "y",
    "lambda_min_L",
    "lambda_max_L",
    "K_norm",
    "D_norm",
    "tauc_norm",
    "dq_h1",
    "dq_h2",
    "resume",
];

/// One row of the run, in `COLUMNS` order (numbers as the FMUs output them).
pub type Row = [f64; 32];

impl crate::sim::Record {
    pub fn row(&self) -> Row {
        let c = &self.cmd;
        [
            self.t,
            c.tau[0],
            c.tau[1],
            c.q_des[0],
            c.q_des[1],
            c.dq_des[0],
            c.dq_des[1],
            c.alpha,
            c.beta,
            c.mode as i32 as f64,
            c.cycle as f64,
            c.r_par,
            c.r_ort,
            c.eta,
            c.gamma,
            c.e_norm,
            self.q[0],
            self.q[1],
            self.dq[0],
            self.dq[1],
            self.fh[0],
            self.fh[1],
            self.x[0],
            self.x[1],
            c.lambda_min_l,
            c.lambda_max_l,
            c.k_norm,
            c.d_norm,
            c.tau_c_norm,
            c.dq_h[0],
            c.dq_h[1],
            f64::from(u8::from(self.resume)),
        ]
    }
}

/// Index of a column by name.
pub fn col(name: &str) -> usize {
    COLUMNS
        .iter()
        .position(|c| *c == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// Writes every `every`-th row as CSV, with shortest round-trip numbers.
pub struct CsvWriter<W: Write> {
    out: W,
    every: u64,
    n: u64,
}

impl<W: Write> CsvWriter<W> {
    pub fn new(mut out: W, every: u64) -> io::Result<Self> {
        writeln!(out, "{}", COLUMNS.join(","))?;
        Ok(CsvWriter {
            out,
            every: every.max(1),
            n: 0,
        })
    }

    pub fn write(&mut self, row: &Row) -> io::Result<()> {
        if self.n.is_multiple_of(self.every) {
            let mut first = true;
            for (i, v) in row.iter().enumerate() {
                if !first {
                    self.out.write_all(b",")?;
                }
                first = false;
                if i == col("mode") || i == col("cycle") || i == col("resume") {
                    write!(self.out, "{}", *v as i64)?;
                } else {
                    write!(self.out, "{v}")?;
                }
            }
            self.out.write_all(b"\n")?;
        }
        self.n += 1;
        Ok(())
    }

    pub fn finish(mut self) -> io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Per-cycle statistics, gathered row by row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CycleStats {
    pub cycle: u32,
    pub r_par: f64,
    pub r_ort: f64,
    pub eta: f64,
    pub gamma: f64,
    pub lambda_min_l: f64,
    pub sum_e2: f64,
    pub n: u64,
    /// samples in safety-stop, robot-dominant, patient-dominant
    pub mode_samples: [u64; 3],
    pub peak_tau: f64,
}

impl CycleStats {
    pub fn rms_e(&self) -> f64 {
        (self.sum_e2 / self.n.max(1) as f64).sqrt()
    }

    pub fn share(&self, mode: Mode) -> f64 {
        self.mode_samples[mode as usize] as f64 / self.n.max(1) as f64
    }

    /// The mode that held most of the cycle.
    pub fn main_mode(&self) -> Mode {
        let i = (0..3).max_by_key(|&i| self.mode_samples[i]).unwrap_or(0);
        [Mode::SafetyStop, Mode::RobotDominant, Mode::PatientDominant][i]
    }
}

/// One line of the mode timeline.
#[derive(Debug, Clone, PartialEq)]
pub struct Switch {
    pub t: f64,
    pub from: Mode,
    pub to: Mode,
    pub reason: String,
}

/// Gathers the timeline and the cycle table from rows (and reasons from the controller's
/// event messages, when the caller has them).
#[derive(Debug, Default)]
pub struct Summary {
    pub cycles: Vec<CycleStats>,
    pub switches: Vec<Switch>,
    last_mode: Option<Mode>,
}

fn mode_of(v: f64) -> Mode {
    match v as i32 {
        1 => Mode::RobotDominant,
        2 => Mode::PatientDominant,
        _ => Mode::SafetyStop,
    }
}

impl Summary {
    pub fn add(&mut self, row: &Row) {
        let cycle = row[col("cycle")] as u32;
        if self.cycles.last().map(|c| c.cycle) != Some(cycle) {
            self.cycles.push(CycleStats {
                cycle,
                r_par: row[col("r_par")],
                r_ort: row[col("r_ort")],
                eta: row[col("eta")],
                gamma: row[col("gamma")],
                ..Default::default()
            });
        }
        let mode = mode_of(row[col("mode")]);
        let c = self.cycles.last_mut().expect("pushed above");
        let e = row[col("e_norm")];
        c.sum_e2 += e * e;
        c.n += 1;
        c.mode_samples[mode as usize] += 1;
        c.lambda_min_l = row[col("lambda_min_L")];
        c.peak_tau = c
            .peak_tau
            .max(libm::hypot(row[col("tau1")], row[col("tau2")]));
        if let Some(prev) = self.last_mode {
            if prev != mode {
                self.switches.push(Switch {
                    t: row[col("time")],
                    from: prev,
                    to: mode,
                    reason: String::new(),
                });
            }
        }
        self.last_mode = Some(mode);
    }

    /// Attach reasons from event lines of the form "t = 4.435 s: a -> b (reason)".
    pub fn attach_reasons<'a>(&mut self, lines: impl IntoIterator<Item = &'a str>) {
        let mut reasons: Vec<(f64, String)> = Vec::new();
        for line in lines {
            let Some(rest) = line.strip_prefix("t = ") else {
                continue;
            };
            let Some((t, tail)) = rest.split_once(" s: ") else {
                continue;
            };
            let (Ok(t), Some(open)) = (t.parse::<f64>(), tail.find(" (")) else {
                continue;
            };
            if tail.contains(" -> ") {
                reasons.push((t, tail[open + 2..tail.len().saturating_sub(1)].to_string()));
            }
        }
        for s in &mut self.switches {
            if let Some((_, r)) = reasons.iter().find(|(t, _)| (t - s.t).abs() < 5e-4) {
                s.reason = r.clone();
            }
        }
    }

    /// The (mode, duration) sequence after merging switches shorter than `min` seconds.
    pub fn mode_sequence(&self) -> Vec<Mode> {
        let mut seq: Vec<Mode> = Vec::new();
        for c in &self.cycles {
            let m = c.main_mode();
            if seq.last() != Some(&m) {
                seq.push(m);
            }
        }
        seq
    }

    pub fn print(&self, out: &mut impl Write) -> io::Result<()> {
        writeln!(out, "Mode timeline")?;
        writeln!(
            out,
            "  {:>9}  {:<16}    {:<16}  reason",
            "t [s]", "from", "to"
        )?;
        for s in &self.switches {
            writeln!(
                out,
                "  {:>9.3}  {:<16} -> {:<16}  {}",
                s.t,
                s.from.name(),
                s.to.name(),
                s.reason
            )?;
        }
        writeln!(out)?;
        writeln!(out, "Per cycle")?;
        writeln!(
            out,
            "  {:>3} {:>8} {:>8} {:>8} {:>8} {:>9} {:>10} {:>6} {:>6} {:>6} {:>9}",
            "j",
            "r_par",
            "r_ort",
            "eta",
            "gamma",
            "lmin(L)",
            "RMS|e|",
            "stop",
            "robot",
            "pat.",
            "max|tau|"
        )?;
        writeln!(
            out,
            "  {:>3} {:>8} {:>8} {:>8} {:>8} {:>9} {:>10} {:>6} {:>6} {:>6} {:>9}",
            "", "N", "N", "1", "1", "N.m.s", "rad", "%", "%", "%", "N.m"
        )?;
        for c in &self.cycles {
            writeln!(
                out,
                "  {:>3} {:>8.3} {:>8.3} {:>8.4} {:>8.4} {:>9.3} {:>10.5} {:>6.1} {:>6.1} {:>6.1} {:>9.2}",
                c.cycle,
                c.r_par,
                c.r_ort,
                c.eta,
                c.gamma,
                c.lambda_min_l,
                c.rms_e(),
                100.0 * c.share(Mode::SafetyStop),
                100.0 * c.share(Mode::RobotDominant),
                100.0 * c.share(Mode::PatientDominant),
                c.peak_tau
            )?;
        }
        Ok(())
    }
}
