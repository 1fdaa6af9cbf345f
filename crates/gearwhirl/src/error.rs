//! Error types, one enum per area, each carrying the numbers that explain it.

use thiserror::Error;

/// An input that is outside its allowed range, unknown or malformed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum InputError {
    /// A numeric field outside its allowed range (or not finite).
    #[error("`{field}` = {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// Dotted path of the field, e.g. `parameters.radial_clearance_m`.
        field: String,
        /// The rejected value, as written.
        value: String,
        /// The allowed range, in words, e.g. `> 0` or `[0, 1)`.
        allowed: String,
    },
    /// A key the study file or `--set` named that does not exist.
    #[error("unknown key `{key}`{}", hint.as_ref().map(|h| format!(" ({h})")).unwrap_or_default())]
    UnknownKey {
        /// The key as given.
        key: String,
        /// Suggestions or the list of valid keys.
        hint: Option<String>,
    },
    /// A value of the wrong kind, or an unparsable file.
    #[error("{field}: {message}")]
    Invalid {
        /// Where the problem is.
        field: String,
        /// What is wrong.
        message: String,
    },
}

impl InputError {
    /// Shorthand for [`InputError::OutOfRange`].
    pub fn range(
        field: impl Into<String>,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> Self {
        InputError::OutOfRange {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// Shorthand for [`InputError::Invalid`].
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        InputError::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }
}

/// Checks that `value` is finite and `> 0`.
pub fn require_positive(field: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(InputError::range(field, value, "finite and > 0"))
    }
}

/// Checks that `value` is finite and `≥ 0`.
pub fn require_non_negative(field: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(InputError::range(field, value, "finite and >= 0"))
    }
}

/// Checks that `value` is finite.
pub fn require_finite(field: &str, value: f64) -> Result<(), InputError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(InputError::range(field, value, "a finite number"))
    }
}

/// Checks `lo <= value < hi` (and finiteness).
pub fn require_in_half_open(field: &str, value: f64, lo: f64, hi: f64) -> Result<(), InputError> {
    if value.is_finite() && value >= lo && value < hi {
        Ok(())
    } else {
        Err(InputError::range(field, value, format!("[{lo}, {hi})")))
    }
}
