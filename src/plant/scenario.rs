//! Scenario files: how the virtual patient behaves, cycle by cycle, and timed events such as a
//! push. TOML, so a user can copy a shipped one and edit it.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};

/// The patient's behaviour during a cycle (every field optional in a `[[cycles]]` entry:
/// what is left out comes from `[patient]`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Behaviour {
    /// stiffness pulling the foot towards the target the patient sees (Eq 11), N/m
    pub k_h: f64,
    /// damping towards the target's velocity (Eq 11), N·s/m
    pub d_h: f64,
    /// effort along the desired path (its sign: + ahead of the robot, − lagging), N
    pub f_par: f64,
    /// effort across the path (positive: to the left of the direction of travel), N
    pub f_ort: f64,
}

impl Default for Behaviour {
    fn default() -> Self {
        Behaviour {
            k_h: 0.0,
            d_h: 0.0,
            f_par: 0.0,
            f_ort: 0.0,
        }
    }
}

/// Overrides for cycles `from..=to` (1-based, cycle j covers [(j−1)T, jT)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CycleRange {
    pub from: u32,
    pub to: u32,
    pub k_h: Option<f64>,
    pub d_h: Option<f64>,
    pub f_par: Option<f64>,
    pub f_ort: Option<f64>,
}

/// A push on top of the behaviour: along and across the path, faded in and out along sin²
/// over `ramp` seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Push {
    pub start: f64,
    pub duration: f64,
    #[serde(default)]
    pub ramp: f64,
    #[serde(default)]
    pub f_par: f64,
    #[serde(default)]
    pub f_ort: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// the task period the cycle numbers refer to, s
    pub period: f64,
    /// how long the scenario is meant to run, s
    pub duration: f64,
    pub patient: Behaviour,
    #[serde(default)]
    pub cycles: Vec<CycleRange>,
    #[serde(default)]
    pub pushes: Vec<Push>,
}

/// The scenarios shipped with the crate, by name.
pub const BUILT_IN: [(&str, &str); 4] = [
    ("paper", include_str!("../../scenarios/paper.toml")),
    ("passive", include_str!("../../scenarios/passive.toml")),
    ("weak", include_str!("../../scenarios/weak.toml")),
    ("strong", include_str!("../../scenarios/strong.toml")),
];

/// A rule of the format a scenario breaks (its values are checked after it parses).
#[derive(Debug, Clone, PartialEq)]
pub enum Rule {
    /// `period` is not a finite number > 0.
    Period { value: f64 },
    /// `duration` is not a finite number > 0.
    Duration { value: f64 },
    /// A `[[cycles]]` range without 1 <= from <= to.
    Cycles { from: u32, to: u32 },
    /// A push (starting at `start`) without duration > 0 and 0 <= 2·ramp <= duration.
    Push { start: f64 },
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Rule::Period { value } => write!(f, "period must be > 0, is {value}"),
            Rule::Duration { value } => write!(f, "duration must be > 0, is {value}"),
            Rule::Cycles { from, to } => {
                write!(f, "cycles from = {from}, to = {to}: need 1 <= from <= to")
            }
            Rule::Push { start } => write!(
                f,
                "push at {start} s: need duration > 0 and 0 <= 2·ramp <= duration"
            ),
        }
    }
}

/// Why a scenario could not be had.
#[derive(Debug)]
pub enum ScenarioError {
    /// No built-in scenario, resources file or absolute path of that name.
    Unknown {
        name: String,
        built_in: Vec<&'static str>,
    },
    /// The file exists (or was named) but cannot be read.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The text is not a scenario (TOML syntax, an unknown or missing field); `path` when it
    /// came from a file.
    Parse {
        path: Option<PathBuf>,
        message: String,
    },
    /// The text parses but breaks `rule`; `path` when it came from a file.
    Invalid { path: Option<PathBuf>, rule: Rule },
}

impl ScenarioError {
    /// The same error, said of the file at `path`.
    fn in_file(self, path: &Path) -> ScenarioError {
        match self {
            ScenarioError::Parse { message, .. } => ScenarioError::Parse {
                path: Some(path.to_path_buf()),
                message,
            },
            ScenarioError::Invalid { rule, .. } => ScenarioError::Invalid {
                path: Some(path.to_path_buf()),
                rule,
            },
            other => other,
        }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let file = |f: &mut fmt::Formatter<'_>, path: &Option<PathBuf>| match path {
            Some(path) => write!(f, "{}: ", path.display()),
            None => Ok(()),
        };
        match self {
            ScenarioError::Unknown { name, built_in } => write!(
                f,
                "unknown scenario `{name}` (built in: {})",
                built_in.join(", ")
            ),
            ScenarioError::Io { path, source } => {
                write!(f, "cannot read scenario {}: {source}", path.display())
            }
            ScenarioError::Parse { path, message } => {
                file(f, path)?;
                write!(f, "scenario: {message}")
            }
            ScenarioError::Invalid { path, rule } => {
                file(f, path)?;
                write!(f, "{rule}")
            }
        }
    }
}

impl std::error::Error for ScenarioError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ScenarioError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl Scenario {
    pub fn parse(text: &str) -> Result<Scenario, ScenarioError> {
        let s: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            path: None,
            message: e.to_string(),
        })?;
        s.check()
            .map_err(|rule| ScenarioError::Invalid { path: None, rule })?;
        Ok(s)
    }

    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text).map_err(|e| e.in_file(path))
    }

    pub fn built_in(name: &str) -> Option<Scenario> {
        BUILT_IN
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, text)| Self::parse(text).expect("shipped scenarios parse"))
    }

    /// A built-in scenario by name, a file in `dir` (an FMU's resources) named `<name>.toml`,
    /// or a file given by its absolute path. A relative path is not searched: an FMU must not
    /// depend on the directory its importer happens to run in.
    pub fn find(name: &str, dir: Option<&Path>) -> Result<Scenario, ScenarioError> {
        if let Some(dir) = dir {
            let path = dir.join(format!("{name}.toml"));
            if path.is_file() {
                return Self::load(&path);
            }
        }
        if let Some(s) = Self::built_in(name) {
            return Ok(s);
        }
        let path = Path::new(name);
        if path.is_absolute() && path.is_file() {
            return Self::load(path);
        }
        Err(ScenarioError::Unknown {
            name: name.to_string(),
            built_in: BUILT_IN.iter().map(|(n, _)| *n).collect(),
        })
    }

    fn check(&self) -> Result<(), Rule> {
        if !(self.period > 0.0 && self.period.is_finite()) {
            return Err(Rule::Period { value: self.period });
        }
        if !(self.duration > 0.0 && self.duration.is_finite()) {
            return Err(Rule::Duration {
                value: self.duration,
            });
        }
        for c in &self.cycles {
            if c.from < 1 || c.to < c.from {
                return Err(Rule::Cycles {
                    from: c.from,
                    to: c.to,
                });
            }
        }
        for p in &self.pushes {
            if p.duration.is_nan() || p.duration <= 0.0 || p.ramp < 0.0 || 2.0 * p.ramp > p.duration
            {
                return Err(Rule::Push { start: p.start });
            }
        }
        Ok(())
    }

    /// The behaviour in force at time t.
    pub fn behaviour_at(&self, t: f64) -> Behaviour {
        // `as` saturates a time beyond i64's cycles; the + 1 must not overflow after it
        // `as` saturates a time beyond i64's cycles; the + 1 must not overflow after it
        let cycle = ((t / self.period + 1e-9).floor() as i64).saturating_add(1);
        let mut b = self.patient;
        for c in &self.cycles {
            if cycle >= c.from as i64 && cycle <= c.to as i64 {
                b.k_h = c.k_h.unwrap_or(b.k_h);
                b.d_h = c.d_h.unwrap_or(b.d_h);
                b.f_par = c.f_par.unwrap_or(b.f_par);
                b.f_ort = c.f_ort.unwrap_or(b.f_ort);
            }
        }
        b
    }

    /// (along, across) push force at time t, N.
    pub fn push_at(&self, t: f64) -> (f64, f64) {
        let mut out = (0.0, 0.0);
        for p in &self.pushes {
            let x = t - p.start;
            if x < 0.0 || x > p.duration {
                continue;
            }
            let edge = x.min(p.duration - x);
            let w = if p.ramp > 0.0 && edge < p.ramp {
                libm::sin(edge / p.ramp * std::f64::consts::FRAC_PI_2).powi(2)
            } else {
                1.0
            };
            out.0 += w * p.f_par;
            out.1 += w * p.f_ort;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_scenario_parses() {
        for (name, _) in BUILT_IN {
            let s = Scenario::built_in(name).unwrap();
            assert_eq!(s.name, name);
        }
    }

    #[test]
    fn cycles_override_the_default_behaviour() {
        let s = Scenario::parse(
            r#"
            name = "t"
            period = 10.0
            duration = 30.0
            patient = { k_h = 5.0, d_h = 1.0, f_par = 0.0, f_ort = 0.0 }
            [[cycles]]
            from = 2
            to = 2
            f_par = -3.0
            [[pushes]]
            start = 21.0
            duration = 2.0
            ramp = 0.5
            f_ort = 40.0
            "#,
        )
        .unwrap();
        assert_eq!(s.behaviour_at(5.0).f_par, 0.0);
        assert_eq!(s.behaviour_at(10.0).f_par, -3.0);
        assert_eq!(s.behaviour_at(15.0).k_h, 5.0);
        assert_eq!(s.behaviour_at(20.0).f_par, 0.0);
        // a time beyond i64's cycles (a master's start time, fuzzed) is past every cycle
        assert_eq!(s.behaviour_at(1e300).f_par, 0.0);
        assert_eq!(s.behaviour_at(f64::MAX).k_h, 5.0);
        assert_eq!(s.push_at(20.9), (0.0, 0.0));
        assert!((s.push_at(21.25).1 - 20.0).abs() < 1e-9);
        assert_eq!(s.push_at(22.0).1, 40.0);
    }

    #[test]
    fn bad_files_are_refused_with_a_reason() {
        let err = Scenario::parse("name = \"x\"\nperiod = 0.0\nduration = 1.0\npatient = { k_h = 0.0, d_h = 0.0, f_par = 0.0, f_ort = 0.0 }").unwrap_err();
        assert!(
            matches!(
                err,
                ScenarioError::Invalid {
                    path: None,
                    rule: Rule::Period { value: 0.0 }
                }
            ),
            "{err}"
        );
        assert_eq!(err.to_string(), "period must be > 0, is 0");
        let err = Scenario::parse("name = \"x\"\nperiod = 1.0\nduration = 1.0\nbogus = 3\npatient = { k_h = 0.0, d_h = 0.0, f_par = 0.0, f_ort = 0.0 }").unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Parse { message, .. } if message.contains("bogus")),
            "{err}"
        );
        let err = Scenario::find("nonexistent", None).unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Unknown { name, built_in }
                if name == "nonexistent" && built_in.contains(&"paper")),
            "{err}"
        );
        // A path relative to the working directory (the tests run in the crate's root, where
        // this file exists) is not looked up; a resources folder and an absolute path are.
        assert!(Path::new("scenarios/weak.toml").is_file());
        assert!(matches!(
            Scenario::find("scenarios/weak.toml", None),
            Err(ScenarioError::Unknown { .. })
        ));
        let here = std::env::temp_dir().join(format!("scenario-{}", std::process::id()));
        std::fs::create_dir_all(&here).unwrap();
        let file = here.join("local.toml");
        std::fs::write(&file, BUILT_IN[0].1).unwrap();
        assert!(Scenario::find("local", Some(&here)).is_ok());
        assert!(Scenario::find("local", None).is_err());
        assert!(Scenario::find(file.to_str().unwrap(), None).is_ok());
        // A file's problems name the file.
        let bad = here.join("bad.toml");
        std::fs::write(&bad, BUILT_IN[0].1.replace("period = ", "period = -")).unwrap();
        let err = Scenario::find("bad", Some(&here)).unwrap_err();
        assert!(
            matches!(&err, ScenarioError::Invalid { path: Some(p), rule: Rule::Period { .. } } if *p == bad),
            "{err}"
        );
        assert!(err
            .to_string()
            .starts_with(&format!("{}: period", bad.display())));
        let err = Scenario::load(&here.join("missing.toml")).unwrap_err();
        assert!(matches!(err, ScenarioError::Io { .. }), "{err}");
        std::fs::remove_dir_all(&here).unwrap();
    }
}
