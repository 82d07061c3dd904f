//! `slipwalk-fmu-package LIBRARY FMU`: packages the built cdylib as an FMU (run by
//! `cargo xtask fmu`).

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let [library, fmu] = args.as_slice() else {
        eprintln!("usage: slipwalk-fmu-package LIBRARY.so OUTPUT.fmu");
        return ExitCode::FAILURE;
    };
    match slipwalk_fmu::package::write_fmu(library, fmu) {
        Ok(()) => {
            println!("{}", fmu.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("slipwalk-fmu-package: {e}");
            ExitCode::FAILURE
        }
    }
}
