//! Subcommands of the `magsheet` binary, one file each.
pub mod compare_fluids;
pub mod convergence;
pub mod field;
pub mod info;
pub mod inspect;
pub mod meniscus;
pub mod merge;
pub mod mesh;
pub mod mill;
pub mod modulus;
pub mod plot;
pub mod response;
pub mod run;
pub mod statics;
pub mod sweep;
pub mod table1;
pub mod track;

/// What a subcommand returns: any library error, reported by `main` without a backtrace.
pub type CliResult = Result<(), Box<dyn std::error::Error>>;

/// Prints an error and its chain of causes on stderr.
pub fn report_error(e: &dyn std::error::Error) {
    eprintln!("error: {e}");
    let mut source = e.source();
    while let Some(cause) = source {
        eprintln!("  caused by: {cause}");
        source = cause.source();
    }
}
