//! Subcommands of the `magsheet` binary, one file each.
pub mod compare_fluids;
pub mod convergence;
pub mod field;
pub mod info;
pub mod inspect;
pub mod meniscus;
pub mod merge;
pub mod mesh;
pub mod modulus;
pub mod plot;
pub mod response;
pub mod run;
pub mod statics;
pub mod sweep;
pub mod table1;

/// What a subcommand returns: any library error, reported by `main` without a backtrace.
pub type CliResult = Result<(), Box<dyn std::error::Error>>;

/// A library error with a hint on its likely cause (printed after the chain of causes).
#[derive(Debug)]
pub struct Hinted {
    pub error: Box<dyn std::error::Error>,
    pub hint: String,
}

impl std::fmt::Display for Hinted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.error.fmt(f)
    }
}

impl std::error::Error for Hinted {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.error.source()
    }
}

/// Prints an error, its chain of causes and, for a [`Hinted`] error, its hint on stderr.
pub fn report_error(e: &(dyn std::error::Error + 'static)) {
    eprintln!("error: {e}");
    let mut source = e.source();
    while let Some(cause) = source {
        eprintln!("  caused by: {cause}");
        source = cause.source();
    }
    if let Some(h) = e.downcast_ref::<Hinted>() {
        eprintln!("hint: {}", h.hint);
    }
}
