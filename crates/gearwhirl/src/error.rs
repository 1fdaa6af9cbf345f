//! Error types, one enum per area, each carrying the numbers that explain it.

use std::fmt::Display;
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

    /// The same error with the field's leading `from` replaced by `to` (a component validated
    /// under its own names, reported under the study key that set it). Field names that do
    /// not start with `from` are kept, except that a field equal to `from` becomes `to`.
    pub fn renamed(self, from: &str, to: &str) -> Self {
        let fix = |f: String| {
            if f == from {
                to.to_owned()
            } else if let Some(rest) = f.strip_prefix(from) {
                format!("{to}{rest}")
            } else {
                f
            }
        };
        match self {
            InputError::OutOfRange {
                field,
                value,
                allowed,
            } => InputError::OutOfRange {
                field: fix(field),
                value,
                allowed,
            },
            InputError::Invalid { field, message } => InputError::Invalid {
                field: fix(field),
                message,
            },
            other => other,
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

/// The field name of a range check: a `&str`, a `&String`, or `format_args!(…)` for an
/// indexed name (`format_args!("q0[{i}]")`), which is formatted only when the check fails —
/// so that validation that passes allocates nothing (Newmark validates on every run, and its
/// allocation test counts every allocation of a run). Not implemented for an owned `String`,
/// so that existing `&format!(…)` arguments stay as they are.
pub trait FieldName {
    /// The name as an owned string (called on failure only).
    fn field_name(self) -> String;
}

impl FieldName for &str {
    fn field_name(self) -> String {
        self.to_owned()
    }
}

impl FieldName for &String {
    fn field_name(self) -> String {
        self.clone()
    }
}

impl FieldName for std::fmt::Arguments<'_> {
    fn field_name(self) -> String {
        self.to_string()
    }
}

// The `allowed` texts of the checks below are part of the messages users and the CLI tests
// see; keep them stable.

/// Checks that `value` is finite and `> 0` (allowed: `finite and > 0`).
pub fn require_positive(field: impl FieldName, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            value,
            "finite and > 0",
        ))
    }
}

/// Checks that `value` is finite and `≥ 0` (allowed: `finite and >= 0`).
pub fn require_non_negative(field: impl FieldName, value: f64) -> Result<(), InputError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            value,
            "finite and >= 0",
        ))
    }
}

/// Checks that `value` is finite (allowed: `a finite number`).
pub fn require_finite(field: impl FieldName, value: f64) -> Result<(), InputError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            value,
            "a finite number",
        ))
    }
}

/// Checks that `value` is finite and `≥ min` (allowed: `finite and >= {min}`).
pub fn require_at_least(field: impl FieldName, value: f64, min: f64) -> Result<(), InputError> {
    if value.is_finite() && value >= min {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            value,
            format!("finite and >= {min}"),
        ))
    }
}

/// Checks that a count (an integer setting) is `≥ min` (allowed: `>= {min}`).
pub fn require_count_at_least<T>(field: impl FieldName, value: T, min: T) -> Result<(), InputError>
where
    T: PartialOrd + Display,
{
    if value >= min {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            value,
            format!(">= {min}"),
        ))
    }
}

/// Checks `lo < value < hi` (allowed: `({lo}, {hi})`; NaN fails).
pub fn require_in_open(
    field: impl FieldName,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<(), InputError> {
    if value > lo && value < hi {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            value,
            format!("({lo}, {hi})"),
        ))
    }
}

/// Checks `lo < value ≤ hi` (allowed: `({lo}, {hi}]`; NaN fails).
pub fn require_in_left_open(
    field: impl FieldName,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<(), InputError> {
    if value > lo && value <= hi {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            value,
            format!("({lo}, {hi}]"),
        ))
    }
}

/// Checks `lo <= value < hi` (and finiteness; allowed: `[{lo}, {hi})`).
pub fn require_in_half_open(
    field: impl FieldName,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<(), InputError> {
    if value.is_finite() && value >= lo && value < hi {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            value,
            format!("[{lo}, {hi})"),
        ))
    }
}

/// A number as a person reads it in a range message: plain for moderate magnitudes, in
/// exponent form (`1e308`, `2.5e14`) for very large or very small ones (`1e308` printed
/// plainly has 309 digits).
pub fn compact_number(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Checks `lo <= value <= hi` (allowed: `[{lo}, {hi}]`, numbers in [`compact_number`] form;
/// NaN and infinities fail for finite bounds).
pub fn require_in_closed(
    field: impl FieldName,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<(), InputError> {
    if value >= lo && value <= hi {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            compact_number(value),
            format!("[{}, {}]", compact_number(lo), compact_number(hi)),
        ))
    }
}

/// Checks `0 < value <= hi` (allowed: `(0, {hi}]`, numbers in [`compact_number`] form; NaN and
/// infinities fail): a positive physical quantity with an upper bound beyond which the input is
/// absurd.
pub fn require_positive_at_most(
    field: impl FieldName,
    value: f64,
    hi: f64,
) -> Result<(), InputError> {
    if value > 0.0 && value <= hi {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            compact_number(value),
            format!("(0, {}]", compact_number(hi)),
        ))
    }
}

/// Checks that a count (an integer setting) lies in `[lo, hi]` (allowed: `[{lo}, {hi}]`).
pub fn require_count_in<T>(field: impl FieldName, value: T, lo: T, hi: T) -> Result<(), InputError>
where
    T: PartialOrd + Display,
{
    if value >= lo && value <= hi {
        Ok(())
    } else {
        Err(InputError::range(
            field.field_name(),
            value,
            format!("[{lo}, {hi}]"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(r: Result<(), InputError>) -> String {
        r.unwrap_err().to_string()
    }

    /// The bounded checks: both ends inclusive (or 0 excluded), NaN and infinities refused,
    /// and very large or small numbers written in exponent form (`1e308`, not 309 digits).
    #[test]
    fn bounded_checks_name_range_in_compact_form() {
        assert_eq!(
            message(require_positive_at_most("model.speed_ratio", 1e308, 100.0)),
            "`model.speed_ratio` = 1e308 is out of range: allowed (0, 100]"
        );
        assert!(require_positive_at_most("s", 100.0, 100.0).is_ok());
        assert!(require_positive_at_most("s", 0.0, 100.0).is_err());
        assert!(require_positive_at_most("s", f64::NAN, 100.0).is_err());
        assert_eq!(
            message(require_in_closed(
                "parameters.rotor_damping_ns_per_m",
                -2.0,
                0.0,
                1e9
            )),
            "`parameters.rotor_damping_ns_per_m` = -2 is out of range: allowed [0, 1e9]"
        );
        assert!(require_in_closed("x", 0.0, 0.0, 1.0).is_ok());
        assert!(require_in_closed("x", 1.0, 0.0, 1.0).is_ok());
        assert!(require_in_closed("x", f64::INFINITY, 0.0, 1e9).is_err());
        assert_eq!(
            message(require_count_in(
                "integration.max_substeps",
                0u32,
                1,
                1 << 20
            )),
            "`integration.max_substeps` = 0 is out of range: allowed [1, 1048576]"
        );
        assert_eq!(compact_number(2.5e14), "2.5e14");
        assert_eq!(compact_number(-0.0001), "-0.0001");
        assert_eq!(compact_number(0.5), "0.5");
        assert_eq!(compact_number(f64::NAN), "NaN");
    }

    /// Oracle: the messages the hand-written checks produced before these helpers (the CLI
    /// tests and users match them), character for character; the accepted boundaries.
    #[test]
    fn helpers_keep_the_messages_and_boundaries() {
        assert_eq!(
            message(require_positive("a.b", -1.0)),
            "`a.b` = -1 is out of range: allowed finite and > 0"
        );
        assert!(require_positive("a", f64::INFINITY).is_err());
        assert_eq!(
            message(require_at_least("newmark.gamma", 0.4, 0.5)),
            "`newmark.gamma` = 0.4 is out of range: allowed finite and >= 0.5"
        );
        assert_eq!(
            message(require_at_least("parameters.stiffness_ratio", 0.9, 1.0)),
            "`parameters.stiffness_ratio` = 0.9 is out of range: allowed finite and >= 1"
        );
        assert!(require_at_least("g", 0.5, 0.5).is_ok());
        assert!(require_at_least("g", f64::INFINITY, 0.5).is_err());
        assert_eq!(
            message(require_count_at_least("parameters.pinion_teeth", 4u32, 5)),
            "`parameters.pinion_teeth` = 4 is out of range: allowed >= 5"
        );
        assert!(require_count_at_least("n", 5u32, 5).is_ok());
        assert_eq!(
            message(require_in_open(
                "parameters.pressure_angle_deg",
                45.0,
                0.0,
                45.0
            )),
            "`parameters.pressure_angle_deg` = 45 is out of range: allowed (0, 45)"
        );
        assert!(require_in_open("x", f64::NAN, 0.0, 1.0).is_err());
        assert!(require_in_open("x", 0.5, 0.0, 1.0).is_ok());
        assert_eq!(
            message(require_in_left_open("statistics_fraction", 0.0, 0.0, 1.0)),
            "`statistics_fraction` = 0 is out of range: allowed (0, 1]"
        );
        assert!(require_in_left_open("x", 1.0, 0.0, 1.0).is_ok());
        let i = 3;
        assert_eq!(
            message(require_finite(format_args!("q0[{i}]"), f64::NAN)),
            "`q0[3]` = NaN is out of range: allowed a finite number"
        );
    }
}
