//! The harness's one error type: bad input (exit code 2) or a failure
//! while running (exit code 1). Its message is one line.

use std::fmt;

/// What went wrong, as one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HarnessError {
    /// Bad input (exit 2) or a run-time failure (exit 1).
    pub kind: ErrorKind,
    /// The message (one line: file, field, reason).
    pub message: String,
}

/// Kinds of [`HarnessError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The command line, a case file or the output directory is bad.
    Input,
    /// The solver or the file system failed during a run.
    Runtime,
}

impl HarnessError {
    /// A bad-input error.
    pub fn input(message: impl Into<String>) -> Self {
        HarnessError {
            kind: ErrorKind::Input,
            message: one_line(message.into()),
        }
    }
    /// A run-time error.
    pub fn runtime(message: impl Into<String>) -> Self {
        HarnessError {
            kind: ErrorKind::Runtime,
            message: one_line(message.into()),
        }
    }
    /// The process exit code.
    pub fn exit_code(&self) -> i32 {
        match self.kind {
            ErrorKind::Input => 2,
            ErrorKind::Runtime => 1,
        }
    }
}

fn one_line(s: String) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

impl fmt::Display for HarnessError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for HarnessError {}
