//! `slipwalk-fmu-package OUTPUT.fmu [LIBRARY.so]`: packages the built cdylib as an FMU (run by
//! `cargo xtask fmu`). The library defaults to the one cargo built next to this binary.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    let library = match args.as_slice() {
        [_] => std::env::current_exe()
            .ok()
            .and_then(|exe| exe.parent().map(slipwalk_fmu::package::built_library)),
        [_, library] => Some(library.clone()),
        _ => None,
    };
    let (Some(fmu), Some(library)) = (args.first(), library) else {
        eprintln!("usage: slipwalk-fmu-package OUTPUT.fmu [LIBRARY.so]");
        return ExitCode::FAILURE;
    };
    match slipwalk_fmu::package::write_fmu(&library, fmu) {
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
