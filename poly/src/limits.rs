//! Upper bounds on the sizes and counts that come from outside (command line, JSON files,
//! library constructors), shared by every pamkit crate (issue 22).
//!
//! Each crate lists its bounds in a `LIMITS` table of [`Limit`]s next to the constant it
//! checks; `pamkit::limits::all()` gathers them, and `docs/reliability.md` holds the table a
//! test regenerates from it. A check runs before anything is allocated, with checked
//! arithmetic where a size is a product, and its message names the value, the limit and the
//! reason, e.g. `horizon: 100000 samples; at most 500 (…)`.

/// Memory one structure a user sizes may take: 4 GiB, a sixth of the 24 GiB machine pamkit is
/// developed and benchmarked on, which leaves room for the rest of the run, the operating
/// system and the other processes beside it. Bounds derived from memory use this budget.
pub const MEMORY_BUDGET_BYTES: u64 = 4 << 30;

/// One documented bound: the field it applies to, its value and why.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limit {
    /// Where the count comes from: a CLI option (`--steps`), a JSON field (`horizon`), or
    /// both (`--substeps`, `SimOptions` substeps).
    pub field: &'static str,
    /// The largest accepted value, in `unit`.
    pub max: u64,
    /// What is counted (`samples`, `bytes`, `cells`, ...).
    pub unit: &'static str,
    /// The memory or time the bound keeps the work within.
    pub reason: &'static str,
}

/// `Some(message)` when `value` exceeds `limit.max`: `"{value} {unit}; at most {max}
/// ({reason})"`; the caller wraps it in its crate's error with the field name.
pub fn exceeded(limit: &Limit, value: u128) -> Option<String> {
    (value > u128::from(limit.max)).then(|| {
        format!(
            "{value} {}; at most {} ({})",
            limit.unit, limit.max, limit.reason
        )
    })
}

/// `count` elements of `elem_bytes` bytes each, as a checked product; `u128` cannot overflow
/// for any product of two `usize`s, so an absurd count is still reported with its size.
pub fn bytes(count: u128, elem_bytes: usize) -> u128 {
    count.saturating_mul(elem_bytes as u128)
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: Limit = Limit {
        field: "f",
        max: 10,
        unit: "things",
        reason: "a reason",
    };

    #[test]
    fn at_the_limit_passes_and_one_past_names_value_limit_and_reason() {
        assert_eq!(exceeded(&L, 10), None);
        assert_eq!(
            exceeded(&L, 11).as_deref(),
            Some("11 things; at most 10 (a reason)")
        );
    }

    #[test]
    fn bytes_saturates_instead_of_wrapping() {
        assert_eq!(bytes(3, 8), 24);
        assert_eq!(bytes(u128::MAX / 2, 8), u128::MAX);
        assert_eq!(MEMORY_BUDGET_BYTES, 4 * 1024 * 1024 * 1024);
    }
}
