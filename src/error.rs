//! One error type for the whole crate: a message that names the offending parameter.

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub struct Error {
    /// The parameter, flag or input the error is about (e.g. "kr", "--freqs").
    pub param: String,
    pub message: String,
}

impl Error {
    pub fn param(param: &str, message: impl Into<String>) -> Self {
        Error {
            param: param.to_string(),
            message: message.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.param, self.message)
    }
}

impl std::error::Error for Error {}
