//! The `magsheet` command line.
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "magsheet", version, about = "Simulate millimetre-scale soft magnetic swimming sheets")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Print the linked SUNDIALS version.
    Info,
}

fn main() {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Info) | None => {
            println!("magsheet {} (SUNDIALS {})", env!("CARGO_PKG_VERSION"), solver_ffi::sundials_version());
        }
    }
}
