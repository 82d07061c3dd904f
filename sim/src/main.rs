//! `slipwalk`: the scenario runner and report maker.

fn main() -> std::process::ExitCode {
    eprintln!("slipwalk: the `slip` and `walk` scenarios are being written (issues 2 and 5)");
    std::process::ExitCode::FAILURE
}
