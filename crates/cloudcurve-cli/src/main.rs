//! The `cloudcurve` command: parses flags, resolves them into library parameters and calls
//! the library. No algorithm lives here.

mod args;
mod commands;
mod progress;
mod resolve;

use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = args::parse();
    #[cfg(unix)]
    remove_temporary_files_on_signals();
    match run(cli) {
        Ok(code) => code,
        Err(err) => {
            // A closed pipe (e.g. `| head`) is not an error worth reporting.
            if let Some(io) = err.downcast_ref::<std::io::Error>() {
                if io.kind() == std::io::ErrorKind::BrokenPipe {
                    return ExitCode::SUCCESS;
                }
            }
            eprintln!("cloudcurve: error: {err:#}");
            ExitCode::from(2)
        }
    }
}

fn run(cli: args::Cli) -> anyhow::Result<ExitCode> {
    if let Some(n) = cli.threads {
        if n == 0 {
            anyhow::bail!("--threads must be at least 1");
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .map_err(|e| anyhow::anyhow!("--threads {n}: {e}"))?;
    }
    match cli.command {
        args::Command::Reconstruct(a) => commands::reconstruct::run(&a),
        args::Command::Generate(a) => commands::generate::run(&a),
        args::Command::Pipe(a) => commands::pipe::run(&a),
        args::Command::Graph(a) => commands::graph::run(&a),
        args::Command::Revolve(a) => commands::revolve::run(&a),
    }?;
    Ok(ExitCode::SUCCESS)
}

/// On SIGINT, SIGTERM or SIGHUP: removes the temporary files of any output being written and
/// keeps the rest from being renamed into place ([`cloudcurve::io::stop_writes`]), then ends
/// the process by the same signal, as its default action would. An interrupted run so
/// leaves no output and no temporary file (RELIABILITY.md, "Interruption").
#[cfg(unix)]
fn remove_temporary_files_on_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    use signal_hook::iterator::Signals;
    let Ok(mut signals) = Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        // Without the handler a signal kills the process at once, as it always did.
        return;
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            cloudcurve::io::stop_writes();
            let _ = signal_hook::low_level::emulate_default_handler(signal);
            std::process::exit(128 + signal);
        }
    });
}
