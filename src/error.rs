//! Error types of the crate.
//!
//! Construction-time validation returns [`Error`]; the integrators return
//! [`IntegrationError`], which converts into [`Error`] with `?`. Both carry the rejected
//! value as a [`Value`]: a number, a count, a length or a piece of text, printed compactly.

use std::fmt;
use std::path::PathBuf;

/// The crate's result type, with [`Error`] as the default error.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A rejected value, as an error reports it.
///
/// Numbers print in the shortest form that round-trips, in scientific notation outside
/// `1e-4 ..= 1e6` (so `f64::MAX` is `1.7976931348623157e308`, not 309 digits); text is
/// cut to [`Value::MAX_TEXT`] characters.
///
/// # Examples
///
/// ```
/// use geardyn::Value;
/// assert_eq!(Value::from(1e308).to_string(), "1e308");
/// assert_eq!(Value::from(0.025).to_string(), "0.025");
/// assert_eq!(Value::from(3usize).to_string(), "3");
/// assert_eq!(Value::from("rk5").to_string(), "\"rk5\"");
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Value {
    /// A real number (possibly NaN or infinite: that may be why it was rejected).
    Number(f64),
    /// A count or a length: a number of points, samples, periods, teeth, components.
    Count(u64),
    /// A name or other text (a method name, a key, a model name).
    Text(String),
    /// No value applies (a missing choice, a combination of other values).
    None,
}

impl Value {
    /// Longest text an error repeats, in characters; longer text is cut with an ellipsis.
    pub const MAX_TEXT: usize = 64;

    /// The number, if the value is one (counts convert).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Number(x) => Some(*x),
            Value::Count(n) => Some(*n as f64),
            _ => None,
        }
    }
}

/// Writes `x` compactly: plain between `1e-4` and `1e6` (and for zero), scientific
/// otherwise, always with the shortest digits that round-trip.
pub(crate) fn fmt_number(x: f64, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    let a = x.abs();
    if !x.is_finite() || a == 0.0 || (1e-4..1e6).contains(&a) {
        write!(f, "{x}")
    } else {
        write!(f, "{x:e}")
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Number(x) => fmt_number(*x, f),
            Value::Count(n) => write!(f, "{n}"),
            Value::Text(s) => {
                let mut chars = s.chars();
                let head: String = chars.by_ref().take(Self::MAX_TEXT).collect();
                if chars.next().is_some() {
                    write!(f, "{head:?}... ({} bytes)", s.len())
                } else {
                    write!(f, "{head:?}")
                }
            }
            Value::None => f.write_str("(none)"),
        }
    }
}

impl From<f64> for Value {
    fn from(x: f64) -> Self {
        Value::Number(x)
    }
}

impl From<f32> for Value {
    fn from(x: f32) -> Self {
        Value::Number(f64::from(x))
    }
}

impl From<usize> for Value {
    fn from(n: usize) -> Self {
        Value::Count(n as u64)
    }
}

impl From<u64> for Value {
    fn from(n: u64) -> Self {
        Value::Count(n)
    }
}

impl From<u32> for Value {
    fn from(n: u32) -> Self {
        Value::Count(u64::from(n))
    }
}

impl From<&str> for Value {
    fn from(s: &str) -> Self {
        Value::Text(s.to_string())
    }
}

impl From<String> for Value {
    fn from(s: String) -> Self {
        Value::Text(s)
    }
}

impl<T: Into<Value>> From<Option<T>> for Value {
    fn from(v: Option<T>) -> Self {
        v.map_or(Value::None, Into::into)
    }
}

/// Everything that can go wrong when building a model or running it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is outside its valid range (or not finite).
    #[error("invalid `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter, as in the constructor or builder setter.
        name: &'static str,
        /// The rejected value.
        value: Value,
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
    /// Shorthand for [`Error::InvalidParameter`]; numbers written out in long plain
    /// digits in `reason` (as `{}` prints 1e308) are rewritten compactly.
    pub fn invalid(name: &'static str, value: impl Into<Value>, reason: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name,
            value: value.into(),
            reason: compact_numbers(reason.into()),
        }
    }
}

/// Rewrites each number of more than 24 characters in `text` (a float printed with `{}`:
/// `1e308` as 309 digits, `1e-300` as 302) in the compact form of [`Value`].
pub(crate) fn compact_numbers(text: String) -> String {
    let is_num = |c: char| c.is_ascii_digit() || c == '.';
    if !text
        .as_bytes()
        .windows(25)
        .any(|w| w.iter().all(|b| b.is_ascii_digit() || *b == b'.'))
    {
        return text;
    }
    let mut out = String::with_capacity(text.len().min(512));
    let mut rest = text.as_str();
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let tail = &rest[start..];
        let end = tail.find(|c: char| !is_num(c)).unwrap_or(tail.len());
        let token = &tail[..end];
        match token.parse::<f64>() {
            Ok(x) if token.len() > 24 => out.push_str(&Value::from(x).to_string()),
            _ => out.push_str(token),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// Failures of the time integration, each with the time at which it happened \[s\].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum IntegrationError {
    /// The step size fell below what the floating-point resolution of `t` allows.
    #[error("step size {} too small at t = {}: the tolerance cannot be met", Value::from(*h), Value::from(*t))]
    StepSizeTooSmall {
        /// Time of the failure.
        t: f64,
        /// The rejected step size.
        h: f64,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("non-finite state at t = {}", Value::from(*t))]
    NonFiniteState {
        /// Time of the failure.
        t: f64,
    },
    /// A sampled output (a force, a stiffness, an acceleration) is NaN or infinite although
    /// the state is finite.
    #[error("non-finite output `{column}` at t = {}", Value::from(*t))]
    NonFiniteOutput {
        /// Name of the output column.
        column: &'static str,
        /// Time of the sample.
        t: f64,
    },
    /// An event function returned NaN, so whether it crossed zero cannot be decided.
    #[error("event function {index} is NaN at t = {}", Value::from(*t))]
    NonFiniteEvent {
        /// Index of the event function.
        index: usize,
        /// Time of the failure.
        t: f64,
    },
    /// The step budget was used up before the end of the time span.
    #[error("more than {max_steps} steps needed, stopped at t = {}", Value::from(*t))]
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
        value: Value,
        /// What was expected.
        reason: String,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_print_compactly() {
        assert_eq!(Value::from(f64::MAX).to_string(), "1.7976931348623157e308");
        assert_eq!(Value::from(-2.5e-7).to_string(), "-2.5e-7");
        assert_eq!(Value::from(0.0).to_string(), "0");
        assert_eq!(Value::from(f64::NAN).to_string(), "NaN");
        assert_eq!(Value::from(123456.0).to_string(), "123456");
        assert_eq!(Value::from(None::<f64>).to_string(), "(none)");
        let long = "x".repeat(100_000);
        let shown = Value::from(long.as_str()).to_string();
        assert!(shown.len() < 100, "{shown}");
        assert!(shown.ends_with("(100000 bytes)"), "{shown}");
    }

    #[test]
    fn long_numbers_in_reasons_are_compacted() {
        let e = Error::invalid("x", 1.0, format!("{} and {} and 12.5", 1e308, 1e-300));
        assert_eq!(e.to_string(), "invalid `x` = 1: 1e308 and 1e-300 and 12.5");
    }

    #[test]
    fn error_messages_carry_the_value() {
        let e = Error::invalid("points", 0usize, "at least 2 are needed");
        assert_eq!(e.to_string(), "invalid `points` = 0: at least 2 are needed");
        assert_eq!(
            Error::invalid("module", 1e308, "too large").to_string(),
            "invalid `module` = 1e308: too large"
        );
    }
}
