//! Checks shared by the controller and the identifier: an input array must be finite, a
//! setting must obey its rule. A failure names the field and the value and converts into the
//! caller's error ([`ControlError`], [`IdentificationError`]), so one `?` reports it.

use crate::error::ControlError;
use crate::identification::IdentificationError;

/// The first non-finite entry of an input group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct NonFinite {
    /// The input group (`eta`, `nu`, `nu_dot`, `mu`, ...).
    pub(crate) field: &'static str,
    /// Index within the group, 1-based as in the FMU names.
    pub(crate) index: usize,
    /// The rejected value.
    pub(crate) value: f64,
}

/// Refuses the first entry of `values` that is NaN or infinite, naming the group `field`.
pub(crate) fn check_finite(field: &'static str, values: &[f64]) -> Result<(), NonFinite> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(NonFinite {
            field,
            index: i + 1,
            value: values[i],
        }),
        None => Ok(()),
    }
}

/// `From<$from> for $error`: its variant `$variant` carrying the same fields.
macro_rules! converts_into {
    ($from:ident => $error:ident::$variant:ident { $($f:ident),+ }) => {
        impl From<$from> for $error {
            fn from(e: $from) -> Self {
                $error::$variant { $($f: e.$f),+ }
            }
        }
    };
}

converts_into!(NonFinite => ControlError::Input { field, index, value });
converts_into!(NonFinite => IdentificationError::Input { field, index, value });

/// What a setting must satisfy, and the reason an error gives when it does not.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rule {
    /// Whether a value obeys the rule (NaN obeys none of the rules here).
    pub(crate) holds: fn(f64) -> bool,
    /// What the value must satisfy, for the error.
    pub(crate) reason: &'static str,
}

/// Finite and above zero.
pub(crate) const POSITIVE: Rule = Rule {
    holds: |v| v.is_finite() && v > 0.0,
    reason: "must be finite and positive",
};

/// Finite and at least zero.
pub(crate) const NON_NEGATIVE: Rule = Rule {
    holds: |v| v.is_finite() && v >= 0.0,
    reason: "must be finite and non-negative",
};

/// A setting that breaks its rule.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct BrokenRule {
    /// The setting's name.
    pub(crate) field: &'static str,
    /// The rejected value.
    pub(crate) value: f64,
    /// What the value must satisfy.
    pub(crate) reason: &'static str,
}

/// Refuses the first row `(field, value, rule)` whose value breaks its rule: a table of
/// settings is checked in its order, so the error names the first bad one.
pub(crate) fn check_rules(rows: &[(&'static str, f64, Rule)]) -> Result<(), BrokenRule> {
    match rows.iter().find(|(_, value, rule)| !(rule.holds)(*value)) {
        Some(&(field, value, rule)) => Err(BrokenRule {
            field,
            value,
            reason: rule.reason,
        }),
        None => Ok(()),
    }
}

converts_into!(BrokenRule => IdentificationError::Setting { field, value, reason });
