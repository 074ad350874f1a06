//! `rehab-cosim`: co-simulates any controller FMU with any leg FMU that follows the rehab-fmu
//! interface contract (README, "Interface contract"), Gauss–Seidel or Jacobi at step h
//! through the workspace's FMI importer, with parameters of either model set from the command
//! line or a TOML/JSON file; writes a CSV of the run and prints a one-line JSON summary. Both
//! FMUs are FMI 2.0 or both FMI 3.0, each one's version read from its description ([`run`]).
//!
//! The library is the binary's engine, public so tests and other tools can drive a run
//! without a process: [`cli::parse`] reads the arguments, [`run::run`] co-simulates. It is
//! also the one place where the two FMUs are coupled by the contract's names: the names
//! ([`contract`]) and one master for both FMI versions ([`master`]), which
//! fmu-build, the workspace's tests and its benchmarks drive too; fmi-import, under them,
//! knows no name of this product.

pub mod cli;
pub mod contract;
pub mod master;
pub mod params;
pub mod run;
pub mod summary;
