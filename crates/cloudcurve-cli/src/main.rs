//! The `cloudcurve` command: parses flags, resolves them into library parameters and calls
//! the library. No algorithm lives here.

mod args;
mod commands;
mod progress;
mod resolve;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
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
    }?;
    Ok(ExitCode::SUCCESS)
}
