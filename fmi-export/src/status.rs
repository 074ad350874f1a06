//! The status a call ends with, in neither version's terms. The faces turn it into
//! `fmi2Status` and `fmi3Status` at the C boundary; the five values mean the same in both
//! standards, and FMI 2.0's `fmi2Pending` has no use here, since every step is synchronous.

/// How a call went, from the importer's point of view; ordered by severity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}
