//! A desired trajectory from a table: one period of it in a CSV file, interpolated by a
//! periodic C² cubic spline ([`super::spline`]), in place of Eq 56.
//!
//! The file: lines starting with `#` (comments) and blank lines are skipped; the first other
//! line is the header `t,q1,q2` (s, rad); then one row per line, t rising strictly from 0.
//! The last row closes the period: its angles are the first row's within [`CLOSE_TOLERANCE`],
//! and its t is the period. At least [`MIN_KNOTS`] rows (the closing one included), at most
//! [`MAX_ROWS`], in at most [`MAX_BYTES`].
//!
//! Rows are counted from 1, the first after the header; every refusal names the file, and the
//! row, its line in the file and the column where they apply.

use super::spline::{Extreme, PeriodicSpline, MIN_KNOTS};
use super::Desired;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// The columns, in the header's order.
pub const COLUMNS: [&str; 3] = ["t", "q1", "q2"];
/// How far the closing row's angles may lie from the first row's, rad.
pub const CLOSE_TOLERANCE: f64 = 1e-9;
/// The most rows a table may have: as many as the learning buffers may have slots.
pub const MAX_ROWS: usize = 1_000_000;
/// The largest file read, bytes (64 bytes for each of [`MAX_ROWS`] rows).
pub const MAX_BYTES: u64 = 64 * MAX_ROWS as u64;

/// One row: the file's line it was on, t and the angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub line: u32,
    pub t: f64,
    pub q: [f64; 2],
}

/// The rows of a table that passed the format's checks.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    rows: Vec<Row>,
}

/// A place in the file: a row (from 1) and its line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct At {
    pub row: usize,
    pub line: u32,
}

impl fmt::Display for At {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "row {} (line {})", self.row, self.line)
    }
}

/// The joint a check concerns: column 2 (q1) or 3 (q2).
fn column(j: usize) -> &'static str {
    COLUMNS[j + 1]
}

/// What is wrong with a table.
#[derive(Debug)]
pub enum Fault {
    /// An absolute path that is no file, or a name that is no file in the resources folder
    /// (`looked`: where it was looked for, when there is a folder).
    NotFound {
        absolute: bool,
        looked: Option<PathBuf>,
    },
    /// The file exists but cannot be read.
    Unreadable {
        path: PathBuf,
        source: std::io::Error,
    },
    /// Larger than [`MAX_BYTES`].
    TooLarge {
        bytes: u64,
    },
    /// Not UTF-8 text (at that line).
    NotText {
        line: u32,
    },
    /// No header line, or not `t,q1,q2`.
    Header {
        line: u32,
        found: String,
    },
    /// A row without three cells.
    Cells {
        at: At,
        count: usize,
    },
    /// A cell that is no number.
    NotNumber {
        at: At,
        column: &'static str,
        text: String,
    },
    /// A cell that is a number but not finite.
    NotFinite {
        at: At,
        column: &'static str,
        text: String,
    },
    TooFewRows {
        rows: usize,
    },
    TooManyRows,
    /// The first row's t is not 0.
    Start {
        at: At,
        t: f64,
    },
    /// t does not rise strictly.
    NotIncreasing {
        at: At,
        t: f64,
        before: f64,
    },
    /// The last row's angle is not the first row's.
    NotClosed {
        at: At,
        column: &'static str,
        first: f64,
        last: f64,
    },
    /// The spline's solution is not finite (rows too close in time).
    Spline,
    /// The period in force is not a whole number of controller samples, or too many of them.
    Period {
        period: f64,
        rule: String,
    },
    /// The path leaves the joint range the supervisor enforces: at a row, or between two.
    Range {
        column: &'static str,
        value: f64,
        t: f64,
        at: At,
        between: Option<At>,
        limit: &'static str,
        bound: f64,
    },
    /// The spline's peak speed is beyond `dq_max`.
    Speed {
        column: &'static str,
        peak: f64,
        t: f64,
        at: At,
        between: Option<At>,
        limit: f64,
    },
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let place = |f: &mut fmt::Formatter<'_>, at: &At, between: &Option<At>| match between {
            None => write!(f, "at {at}"),
            Some(next) => write!(f, "between {at} and {next}"),
        };
        match self {
            Fault::NotFound { absolute: true, .. } => f.write_str("no such file"),
            Fault::NotFound {
                looked: Some(p), ..
            } => write!(
                f,
                "no such file (a name that is not an absolute path is a file of the FMU's \
                 resources folder, here {})",
                p.display()
            ),
            Fault::NotFound { looked: None, .. } => f.write_str(
                "no such file: not an absolute path, and the importer gave no resources folder \
                 to find it in",
            ),
            Fault::Unreadable { path, source } => {
                write!(f, "cannot read {}: {source}", path.display())
            }
            Fault::TooLarge { bytes } => write!(
                f,
                "the file is larger than {MAX_BYTES} bytes ({bytes} or more): one period of at \
                 most {MAX_ROWS} rows is expected"
            ),
            Fault::NotText { line } => write!(f, "line {line} is not UTF-8 text"),
            Fault::Header { line, found } => write!(
                f,
                "line {line}: the header must be `t,q1,q2` (s, rad), is `{found}`"
            ),
            Fault::Cells { at, count } => {
                write!(f, "{at}: 3 cells (t,q1,q2) expected, {count} found")
            }
            Fault::NotNumber { at, column, text } => {
                write!(f, "{at}, column {column}: `{text}` is not a number")
            }
            Fault::NotFinite { at, column, text } => {
                write!(f, "{at}, column {column}: `{text}` is not a finite number")
            }
            Fault::TooFewRows { rows } => write!(
                f,
                "{rows} rows, fewer than {MIN_KNOTS} (one period, the closing row included)"
            ),
            Fault::TooManyRows => write!(f, "more than {MAX_ROWS} rows"),
            Fault::Start { at, t } => {
                write!(f, "{at}, column t: the period must start at t = 0, is {t}")
            }
            Fault::NotIncreasing { at, t, before } => write!(
                f,
                "{at}, column t: t must rise strictly, but {t} follows {before}"
            ),
            Fault::NotClosed {
                at,
                column,
                first,
                last,
            } => write!(
                f,
                "{at}, column {column}: the last row must close the period (its angles the \
                 first row's within {CLOSE_TOLERANCE} rad), but {column} = {last} and the first \
                 row's is {first}"
            ),
            Fault::Spline => {
                f.write_str("the spline through the rows is not finite (rows too close in time)")
            }
            Fault::Period { period, rule } => write!(f, "the task period {period} s {rule}"),
            Fault::Range {
                column,
                value,
                t,
                at,
                between,
                limit,
                bound,
            } => {
                place(f, at, between)?;
                write!(
                    f,
                    ", column {column}: the path reaches {value} rad at t = {t} s, beyond the \
                     supervisor's {limit} = {bound} rad"
                )
            }
            Fault::Speed {
                column,
                peak,
                t,
                at,
                between,
                limit,
            } => {
                place(f, at, between)?;
                write!(
                    f,
                    ", column {column}: the spline's peak speed |dq_d| = {peak} rad/s at t = {t} \
                     s exceeds dq_max = {limit} rad/s: the supervisor would stop the robot on it \
                     (slow it with trajectory_period)"
                )
            }
        }
    }
}

/// A table refused: the file as the parameter names it, and what is wrong.
#[derive(Debug)]
pub struct TableError {
    pub file: String,
    pub fault: Fault,
}

impl fmt::Display for TableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.file, self.fault)
    }
}

impl std::error::Error for TableError {}

fn cell(text: &str, at: At, column: &'static str) -> Result<f64, Fault> {
    let text = text.trim();
    let v: f64 = text.parse().map_err(|_| Fault::NotNumber {
        at,
        column,
        text: text.to_string(),
    })?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Fault::NotFinite {
            at,
            column,
            text: text.to_string(),
        })
    }
}

impl Table {
    /// The rows of a file's bytes, checked against the format.
    pub fn parse(bytes: &[u8]) -> Result<Table, Fault> {
        let text = std::str::from_utf8(bytes).map_err(|e| Fault::NotText {
            line: 1 + bytes[..e.valid_up_to()]
                .iter()
                .filter(|&&b| b == b'\n')
                .count() as u32,
        })?;
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i as u32 + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        match lines.next() {
            Some((line, header)) => {
                let cells: Vec<&str> = header.split(',').map(str::trim).collect();
                if cells != COLUMNS {
                    return Err(Fault::Header {
                        line,
                        found: header.chars().take(80).collect(),
                    });
                }
            }
            None => {
                return Err(Fault::Header {
                    line: text.lines().count() as u32 + 1,
                    found: "(end of file)".into(),
                })
            }
        }
        let mut rows: Vec<Row> = Vec::new();
        for (line, l) in lines {
            if rows.len() == MAX_ROWS {
                return Err(Fault::TooManyRows);
            }
            let at = At {
                row: rows.len() + 1,
                line,
            };
            let cells: Vec<&str> = l.split(',').collect();
            if cells.len() != 3 {
                return Err(Fault::Cells {
                    at,
                    count: cells.len(),
                });
            }
            let t = cell(cells[0], at, COLUMNS[0])?;
            let q = [
                cell(cells[1], at, COLUMNS[1])?,
                cell(cells[2], at, COLUMNS[2])?,
            ];
            match rows.last() {
                None if t != 0.0 => return Err(Fault::Start { at, t }),
                Some(before) if t <= before.t => {
                    return Err(Fault::NotIncreasing {
                        at,
                        t,
                        before: before.t,
                    })
                }
                _ => {}
            }
            rows.push(Row { line, t, q });
        }
        if rows.len() < MIN_KNOTS {
            return Err(Fault::TooFewRows { rows: rows.len() });
        }
        let (first, last) = (rows[0], rows[rows.len() - 1]);
        for j in 0..2 {
            if (last.q[j] - first.q[j]).abs() > CLOSE_TOLERANCE {
                return Err(Fault::NotClosed {
                    at: At {
                        row: rows.len(),
                        line: last.line,
                    },
                    column: column(j),
                    first: first.q[j],
                    last: last.q[j],
                });
            }
        }
        Ok(Table { rows })
    }

    /// The table in the file at `path` (`file` is how the parameter names it).
    pub fn read(path: &Path, file: &str) -> Result<Table, TableError> {
        let failed = |fault| TableError {
            file: file.to_string(),
            fault,
        };
        let unreadable = |source| {
            failed(Fault::Unreadable {
                path: path.to_path_buf(),
                source,
            })
        };
        let f = std::fs::File::open(path).map_err(unreadable)?;
        let mut bytes = Vec::new();
        f.take(MAX_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(unreadable)?;
        if bytes.len() as u64 > MAX_BYTES {
            return Err(failed(Fault::TooLarge {
                bytes: bytes.len() as u64,
            }));
        }
        Table::parse(&bytes).map_err(failed)
    }

    /// The table a `trajectory` parameter names: an absolute path, or a file in `resources`
    /// (the FMU's resources folder; `..` may not lead out of it). A relative path is not
    /// looked up in the working directory: an FMU must not depend on where its importer runs.
    pub fn find(name: &str, resources: Option<&Path>) -> Result<Table, TableError> {
        let given = Path::new(name);
        let path = if given.is_absolute() {
            Some(given.to_path_buf())
        } else if given
            .components()
            .all(|c| matches!(c, Component::Normal(_) | Component::CurDir))
        {
            resources.map(|dir| dir.join(given))
        } else {
            None
        };
        match path {
            Some(p) if p.is_file() => Table::read(&p, name),
            looked => Err(TableError {
                file: name.to_string(),
                fault: Fault::NotFound {
                    absolute: given.is_absolute(),
                    looked: looked.filter(|_| !given.is_absolute()),
                },
            }),
        }
    }

    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// The table's own period: its last t, s.
    pub fn period(&self) -> f64 {
        self.rows[self.rows.len() - 1].t
    }
}

/// The supervisor's limits a table must keep to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    pub q_min: [f64; 2],
    pub q_max: [f64; 2],
    pub dq_max: f64,
}

/// A table's spline, time-scaled to the task period in force: the desired trajectory the
/// controller follows in place of Eq 56. It keeps the file's name and each row's line, so
/// that a refusal can say where; all of it is part of the FMU state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableTrajectory {
    file: String,
    /// the table's own period (its last t), s
    table_period: f64,
    lines: Vec<u32>,
    spline: PeriodicSpline,
}

impl TableTrajectory {
    /// The spline through `table`, run at `period` (the table's own period, or the
    /// `trajectory_period` that time-scales it).
    pub fn new(file: &str, table: &Table, period: f64) -> Result<TableTrajectory, TableError> {
        let rows = table.rows();
        let t: Vec<f64> = rows.iter().map(|r| r.t).collect();
        let q: Vec<[f64; 2]> = rows.iter().map(|r| r.q).collect();
        let spline = PeriodicSpline::through(&t, &q).ok_or(TableError {
            file: file.to_string(),
            fault: Fault::Spline,
        })?;
        let spline = spline.time_scaled(period);
        Ok(TableTrajectory {
            file: file.to_string(),
            table_period: table.period(),
            lines: rows.iter().map(|r| r.line).collect(),
            spline,
        })
    }

    /// The file, as the `trajectory` parameter names it.
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The task period the spline runs at, s.
    pub fn period(&self) -> f64 {
        self.spline.period()
    }

    /// The table's own period (its last t), s.
    pub fn table_period(&self) -> f64 {
        self.table_period
    }

    pub fn spline(&self) -> &PeriodicSpline {
        &self.spline
    }

    /// q_d, q̇_d, q̈_d at time t (the period repeats).
    pub fn at(&self, t: f64) -> Desired {
        self.spline.at(t)
    }

    fn at_row(&self, i: usize) -> At {
        At {
            row: i + 1,
            line: self.lines.get(i).copied().unwrap_or(0),
        }
    }

    fn place(&self, e: &Extreme) -> (At, Option<At>) {
        let at = self.at_row(e.interval);
        (at, (!e.at_knot).then(|| self.at_row(e.interval + 1)))
    }

    fn refused(&self, fault: Fault) -> TableError {
        TableError {
            file: self.file.clone(),
            fault,
        }
    }

    /// The path against the supervisor's limits: within the joint range everywhere (between
    /// the rows too, where the cubic may overshoot them), and no faster than `dq_max`.
    pub fn check(&self, limits: &Limits) -> Result<(), TableError> {
        const NAMES: [(&str, &str); 2] = [("q1_min", "q1_max"), ("q2_min", "q2_max")];
        // a row beyond a limit is named as that row, before anything between the rows
        for (i, k) in self.spline.knots().iter().enumerate() {
            for (j, (lo, hi)) in NAMES.iter().enumerate() {
                let v = k.q[j];
                let (limit, bound) = if v < limits.q_min[j] {
                    (*lo, limits.q_min[j])
                } else if v > limits.q_max[j] {
                    (*hi, limits.q_max[j])
                } else {
                    continue;
                };
                return Err(self.refused(Fault::Range {
                    column: column(j),
                    value: v,
                    t: k.t,
                    at: self.at_row(i),
                    between: None,
                    limit,
                    bound,
                }));
            }
        }
        for (j, (lo_name, hi_name)) in NAMES.iter().enumerate() {
            let (lo, hi) = self.spline.range(j);
            for (e, limit, bound, beyond) in [
                (lo, *lo_name, limits.q_min[j], lo.value < limits.q_min[j]),
                (hi, *hi_name, limits.q_max[j], hi.value > limits.q_max[j]),
            ] {
                if beyond {
                    let (at, between) = self.place(&e);
                    return Err(self.refused(Fault::Range {
                        column: column(j),
                        value: e.value,
                        t: e.t,
                        at,
                        between,
                        limit,
                        bound,
                    }));
                }
            }
        }
        for j in 0..2 {
            let peak = self.spline.peak_speed(j);
            if peak.value > limits.dq_max {
                let (at, between) = self.place(&peak);
                return Err(self.refused(Fault::Speed {
                    column: column(j),
                    peak: peak.value,
                    t: peak.t,
                    at,
                    between,
                    limit: limits.dq_max,
                }));
            }
        }
        Ok(())
    }

    /// Is this a table trajectory [`TableTrajectory::new`] could have made? (A state restored
    /// from bytes must be, before anything evaluates it.)
    pub fn well_formed(&self) -> Result<(), String> {
        self.spline.well_formed()?;
        if self.lines.len() != self.spline.knots().len() {
            return Err("the trajectory's rows do not match its spline".into());
        }
        if !(self.table_period > 0.0 && self.table_period.is_finite()) {
            return Err(format!(
                "the trajectory's table period is {} s",
                self.table_period
            ));
        }
        Ok(())
    }

    /// The period in force refused: `rule` says why.
    pub fn period_error(file: &str, period: f64, rule: String) -> TableError {
        TableError {
            file: file.to_string(),
            fault: Fault::Period { period, rule },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "# a comment\nt,q1,q2\n0,0.5,-1.0\n1,0.6,-1.1\n2,0.7,-1.2\n3,0.6,-1.3\n\
                        4,0.5,-1.2\n5,0.4,-1.1\n6,0.45,-1.05\n7,0.5,-1.0\n";

    fn fault(text: &str) -> Fault {
        Table::parse(text.as_bytes()).expect_err("refused")
    }

    #[test]
    fn a_good_table_parses_with_its_lines() {
        let t = Table::parse(GOOD.as_bytes()).unwrap();
        assert_eq!(t.rows().len(), 8);
        assert_eq!(t.rows()[0].line, 3);
        assert_eq!(t.period(), 7.0);
        // CRLF, spaces, a trailing blank line and a comment between rows
        let crlf = GOOD
            .replace('\n', "\r\n")
            .replace("3,0.6", "# held\r\n 3 , 0.6")
            + "\r\n";
        let t2 = Table::parse(crlf.as_bytes()).unwrap();
        assert_eq!(t2.rows().len(), 8);
        assert_eq!(t2.rows()[3].q, [0.6, -1.3]);
        assert_eq!(t2.rows()[3].line, 7);
    }

    #[test]
    fn every_format_rule_is_refused_where_it_is_broken() {
        let f = fault(&GOOD.replace("t,q1,q2", "time,q1,q2"));
        assert!(matches!(f, Fault::Header { line: 2, .. }), "{f}");
        assert!(f.to_string().contains("`time,q1,q2`"), "{f}");
        assert!(matches!(fault("# nothing\n"), Fault::Header { .. }));
        let f = fault(&GOOD.replace("2,0.7,-1.2", "2,0.7"));
        assert!(
            matches!(
                f,
                Fault::Cells {
                    at: At { row: 3, line: 5 },
                    count: 2
                }
            ),
            "{f}"
        );
        let f = fault(&GOOD.replace("2,0.7,-1.2", "2,abc,-1.2"));
        assert_eq!(
            f.to_string(),
            "row 3 (line 5), column q1: `abc` is not a number"
        );
        let f = fault(&GOOD.replace("2,0.7,-1.2", "2,0.7,NaN"));
        assert_eq!(
            f.to_string(),
            "row 3 (line 5), column q2: `NaN` is not a finite number"
        );
        let f = fault(&GOOD.replace("3,0.6", "inf,0.6"));
        assert!(matches!(f, Fault::NotFinite { column: "t", .. }), "{f}");
        let f = fault(&GOOD.replace("0,0.5,-1.0", "0.1,0.5,-1.0"));
        assert!(
            matches!(
                f,
                Fault::Start {
                    at: At { row: 1, .. },
                    ..
                }
            ),
            "{f}"
        );
        let f = fault(&GOOD.replace("4,0.5", "3,0.5"));
        assert!(
            matches!(
                f,
                Fault::NotIncreasing {
                    at: At { row: 5, line: 7 },
                    ..
                }
            ),
            "{f}"
        );
        let f = fault(&GOOD.replace("7,0.5,-1.0", "7,0.5,-1.00001"));
        assert!(
            matches!(
                f,
                Fault::NotClosed {
                    at: At { row: 8, line: 10 },
                    column: "q2",
                    ..
                }
            ),
            "{f}"
        );
        // within 1e-9 rad it closes
        assert!(Table::parse(GOOD.replace("7,0.5,-1.0", "7,0.5,-1.0000000005").as_bytes()).is_ok());
        let f = fault(&GOOD.replace("6,0.45,-1.05\n", ""));
        assert!(matches!(f, Fault::TooFewRows { rows: 7 }), "{f}");
        let mut bytes = GOOD.as_bytes().to_vec();
        bytes.insert(GOOD.find("4,0.5").unwrap(), 0xff);
        assert!(matches!(
            Table::parse(&bytes),
            Err(Fault::NotText { line: 7 })
        ));
    }

    #[test]
    fn a_name_is_an_absolute_path_or_a_file_in_the_resources() {
        let dir = std::env::temp_dir().join(format!("table-find-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("good.csv"), GOOD).unwrap();
        assert!(Table::find("good.csv", Some(&dir)).is_ok());
        let abs = dir.join("good.csv");
        assert!(Table::find(abs.to_str().unwrap(), None).is_ok());
        let e = Table::find("good.csv", None).unwrap_err();
        assert!(
            matches!(
                e.fault,
                Fault::NotFound {
                    looked: None,
                    absolute: false
                }
            ),
            "{e}"
        );
        let gone = dir.join("gone.csv");
        let e = Table::find(gone.to_str().unwrap(), Some(&dir)).unwrap_err();
        assert_eq!(e.to_string(), format!("{}: no such file", gone.display()));
        let e = Table::find("missing.csv", Some(&dir)).unwrap_err();
        assert!(
            e.to_string().starts_with("missing.csv: no such file"),
            "{e}"
        );
        // not out of the resources folder
        let sub = dir.join("sub");
        std::fs::create_dir_all(&sub).unwrap();
        assert!(Table::find("../good.csv", Some(&sub)).is_err());
        // a directory is no file; an unreadable one says why
        assert!(Table::find(dir.to_str().unwrap(), None).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_limits_are_checked_on_the_spline_between_the_rows() {
        let table = Table::parse(GOOD.as_bytes()).unwrap();
        let tr = TableTrajectory::new("good.csv", &table, 7.0).unwrap();
        let (lo, hi) = tr.spline().range(0);
        let wide = Limits {
            q_min: [-1.0, -2.0],
            q_max: [1.0, 0.0],
            dq_max: 3.0,
        };
        tr.check(&wide).unwrap();
        // a bound between the largest row (0.7) and the spline's overshoot above it
        assert!(hi.value > 0.7, "{hi:?}");
        let tight = Limits {
            q_max: [0.5 * (0.7 + hi.value), 0.0],
            ..wide
        };
        let e = tr.check(&tight).unwrap_err();
        let s = e.to_string();
        assert!(s.starts_with("good.csv: between row "), "{s}");
        assert!(s.contains("column q1") && s.contains("q1_max"), "{s}");
        // below a row itself: named at that row
        let low = Limits {
            q_min: [0.45, -2.0],
            ..wide
        };
        let s = tr.check(&low).unwrap_err().to_string();
        assert!(lo.value < 0.4 + 1e-12, "{lo:?}");
        assert!(s.contains("q1_min"), "{s}");
        // too fast: the peak and the limit named; slower, it passes
        let peak = tr
            .spline()
            .peak_speed(1)
            .value
            .max(tr.spline().peak_speed(0).value);
        let slow = Limits {
            dq_max: 0.9 * peak,
            ..wide
        };
        let s = tr.check(&slow).unwrap_err().to_string();
        let q1 = tr.spline().peak_speed(0).value;
        assert!(q1 > slow.dq_max, "q1 is the first too fast");
        assert!(
            s.contains(&format!("peak speed |dq_d| = {q1} rad/s")),
            "{s}"
        );
        assert!(
            s.contains(&format!("dq_max = {} rad/s", slow.dq_max)),
            "{s}"
        );
        let slower = TableTrajectory::new("good.csv", &table, 14.0).unwrap();
        slower.check(&slow).unwrap();
        assert_eq!(slower.period(), 14.0);
        assert_eq!(slower.table_period(), 7.0);
    }
}
