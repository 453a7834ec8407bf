//! One error type for the whole crate: a message that names what it is about — a model
//! parameter (`kr`) or an input of a request (`duration`). The front ends say how the user
//! typed that input (`request::named`: `--duration` on the command line, the page's field).

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub struct Error {
    /// The model parameter or the request input the error is about (e.g. "kr", "freqs").
    pub param: String,
    pub message: String,
    /// `param` is a request input (a command-line option), not a model parameter.
    pub input: bool,
}

impl Error {
    /// An error about a model parameter (or a named part of the model, such as "model").
    pub fn param(param: &str, message: impl Into<String>) -> Self {
        Error {
            param: param.to_string(),
            message: message.into(),
            input: false,
        }
    }

    /// An error about an input of a request: `name` is the option's name without dashes
    /// ("duration", "wheel-mode"), as in the request types.
    pub fn input(name: &str, message: impl Into<String>) -> Self {
        Error {
            param: name.to_string(),
            message: message.into(),
            input: true,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", self.param, self.message)
    }
}

impl std::error::Error for Error {}
