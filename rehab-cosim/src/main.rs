//! `rehab-cosim --controller C.fmu --leg L.fmu [--stop S] [--step H] [--set NAME=VALUE ...]
//! [--coupling gauss-seidel|jacobi] [--params FILE] [--out run.csv]`: see `--help`.

use std::process::ExitCode;

fn main() -> ExitCode {
    match rehab_cosim::cli::main(std::env::args().skip(1)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("rehab-cosim: error: {}", f.message);
            ExitCode::from(f.code.clamp(1, 255) as u8)
        }
    }
}
