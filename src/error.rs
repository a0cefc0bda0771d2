//! Error types of the crate.
//!
//! Construction-time validation returns [`Error`]; the integrators return
//! [`IntegrationError`], which converts into [`Error`] with `?`.

use std::path::PathBuf;

/// The crate's result type, with [`Error`] as the default error.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong when building a model or running it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A numeric parameter is outside its valid range (or not finite).
    #[error("invalid `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter, as in the constructor or builder setter.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What was expected.
        reason: String,
    },
    /// The gear geometry is inconsistent as a whole (a cross-field check failed).
    #[error("invalid gear geometry: {reason}")]
    InvalidGeometry {
        /// What is wrong, with the values involved.
        reason: String,
    },
    /// A tabulated curve (stiffness, load sharing) is unusable.
    #[error("invalid table `{name}`: {reason}")]
    InvalidTable {
        /// Name of the table.
        name: &'static str,
        /// What is wrong, with the index and value involved.
        reason: String,
    },
    /// A scenario file has a missing, unknown or out-of-range key.
    #[error("scenario key `{key}`: {reason}")]
    Scenario {
        /// The dotted key path, for example `mesh.backlash`.
        key: String,
        /// What is wrong.
        reason: String,
    },
    /// A file could not be read or written.
    #[error("cannot access `{path}`: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The time integration failed.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
}

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(name: &'static str, value: f64, reason: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name,
            value,
            reason: reason.into(),
        }
    }
}

/// Failures of the time integration, each with the time at which it happened \[s\].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegrationError {
    /// The step size fell below what the floating-point resolution of `t` allows.
    #[error("step size {h} too small at t = {t}: the tolerance cannot be met")]
    StepSizeTooSmall {
        /// Time of the failure.
        t: f64,
        /// The rejected step size.
        h: f64,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("non-finite state at t = {t}")]
    NonFiniteState {
        /// Time of the failure.
        t: f64,
    },
    /// An event function returned NaN, so whether it crossed zero cannot be decided.
    #[error("event function {index} is NaN at t = {t}")]
    NonFiniteEvent {
        /// Index of the event function.
        index: usize,
        /// Time of the failure.
        t: f64,
    },
    /// The step budget was used up before the end of the time span.
    #[error("more than {max_steps} steps needed, stopped at t = {t}")]
    TooManySteps {
        /// Time reached.
        t: f64,
        /// The step budget.
        max_steps: usize,
    },
    /// A solver setting or the time span is invalid.
    #[error("invalid solver setting `{name}` = {value}: {reason}")]
    InvalidSetting {
        /// Name of the setting.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What was expected.
        reason: String,
    },
}
