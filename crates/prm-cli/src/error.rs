//! The CLI's error: one sentence for the user and the exit code it maps to.

use std::fmt;
use std::process::ExitCode;

/// Exit code for success.
pub const EXIT_OK: u8 = 0;
/// Exit code for a well-posed problem with no answer (no path, infeasible).
pub const EXIT_NO_ANSWER: u8 = 1;
/// Exit code for bad input (files, flags, values).
pub const EXIT_BAD_INPUT: u8 = 2;

/// A failure reported to the user as one sentence on stderr, with its exit code.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    /// Exit code: [`EXIT_NO_ANSWER`] or [`EXIT_BAD_INPUT`].
    pub code: u8,
    /// The sentence printed after `prm: ` (lowercase start, no trailing period).
    pub message: String,
}

impl CliError {
    /// Bad input: exit code 2.
    pub fn input(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_BAD_INPUT,
            message: message.into(),
        }
    }

    /// A well-posed problem with no answer: exit code 1.
    pub fn no_answer(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_NO_ANSWER,
            message: message.into(),
        }
    }

    /// The process exit code.
    pub fn exit_code(&self) -> ExitCode {
        ExitCode::from(self.code)
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CliError {}

/// Result of a CLI command.
pub type CliResult<T = ()> = Result<T, CliError>;
