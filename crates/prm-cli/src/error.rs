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
    /// Whether the command's output already says it (the JSON of an answer of no path, with
    /// its `"reason"`), so that it is not said again on stderr: only the exit code tells.
    pub reported: bool,
}

impl CliError {
    /// Bad input: exit code 2.
    pub fn input(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_BAD_INPUT,
            message: message.into(),
            reported: false,
        }
    }

    /// A well-posed problem with no answer: exit code 1.
    pub fn no_answer(message: impl Into<String>) -> Self {
        Self {
            code: EXIT_NO_ANSWER,
            message: message.into(),
            reported: false,
        }
    }

    /// This error, marked as said by the command's output (see [`CliError::reported`]):
    /// `main` exits with its code without printing it.
    pub fn already_reported(self) -> Self {
        Self {
            reported: true,
            ..self
        }
    }

    /// This error, [`already_reported`](Self::already_reported) when `json` (the rule of
    /// `--json` outputs: what the JSON on stdout says is not said again on stderr).
    pub fn reported_if(self, json: bool) -> Self {
        if json { self.already_reported() } else { self }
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
