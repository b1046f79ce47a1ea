//! Upper bounds on the HJB synthesis's user-set sizes (issue 22): the degree and the
//! monomials it implies (`synth hjb --degree`, the system file's `n`, a law's or a table's
//! `degree` and `nstates`) and the cells of a scheduled table (`synth table --grid`), checked
//! before any basis or table is allocated. The table is in `docs/reliability.md`.

use crate::HjbError;
use pamkit_poly::limits::exceeded;
pub use pamkit_poly::limits::Limit;

/// Degree of a synthesised feedback, a law or a table.
pub const DEGREE: Limit = Limit {
    field: "degree",
    max: 32,
    unit: "degree",
    reason: "time: each degree's step multiplies series of that degree (work growing with the \
             square of the monomials); the seeds use 3, and a truncated power series gains \
             nothing on the loops' domain long before 32",
};

/// Monomials of the value function (all degrees up to `k + 1` in `n` states).
pub const MONOMIALS: Limit = Limit {
    field: "degree, n, nstates",
    max: 100_000,
    unit: "value-function monomials",
    reason: "memory and time: each degree's equation is a dense solve in its monomials, so \
             1e5 is already hours and gigabytes",
};

/// Grid points of a scheduled table (`points` of both axes multiplied).
pub const GRID_CELLS: Limit = Limit {
    field: "grid, axes[i].points",
    max: 1_000_000,
    unit: "grid points",
    reason: "memory and time: one synthesis and one law (about 1 kB) per point, 1 GB and \
             hours at 1e6; the seed's table has 101 x 51",
};

/// The HJB crate's bounds, for the docs table.
pub const LIMITS: &[Limit] = &[DEGREE, MONOMIALS, GRID_CELLS];

/// `Err(HjbError::Invalid)` naming `field` when `value` exceeds `limit`.
pub(crate) fn check(limit: &Limit, field: &str, value: u128) -> Result<(), HjbError> {
    match exceeded(limit, value) {
        Some(reason) => Err(HjbError::invalid(field, reason)),
        None => Ok(()),
    }
}

/// `C(n + d, n)`, the number of monomials of degree `<= d` in `n` variables, saturating
/// (computed as `C(n + d, min(n, d))` with exact integer steps until it passes `u128`).
pub(crate) fn monomials_up_to(n: usize, d: u32) -> u128 {
    let (n, d) = (n as u128, u128::from(d));
    let k = n.min(d);
    let mut c: u128 = 1;
    for i in 1..=k {
        // c = C(n + d - k + i, i), exact at every step.
        c = match c.checked_mul(n + d - k + i) {
            Some(v) => v / i,
            None => return u128::MAX,
        };
    }
    c
}

/// The degree and monomial bounds for a series of `degree` in `n` variables (the value
/// function has degree `degree + 1`); `field` names where the degree came from.
pub(crate) fn check_degree(field: &str, n: usize, degree: u32) -> Result<(), HjbError> {
    check(&DEGREE, field, u128::from(degree))?;
    let unknowns = monomials_up_to(n, degree + 1);
    exceeded(&MONOMIALS, unknowns).map_or(Ok(()), |reason| {
        Err(HjbError::invalid(
            field,
            format!("degree {degree} in {n} states needs {reason}"),
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn monomial_counts_match_the_binomial_coefficient() {
        // C(n + d, n) by Pascal's rule, independently.
        let mut pascal = vec![vec![1u128; 40]; 40];
        for i in 1..40 {
            for j in 1..40 {
                pascal[i][j] = pascal[i - 1][j] + pascal[i][j - 1];
            }
        }
        for (n, row) in pascal.iter().enumerate().take(20) {
            for (d, &c) in row.iter().enumerate().take(20) {
                assert_eq!(monomials_up_to(n, d as u32), c, "n {n} d {d}");
            }
        }
        assert_eq!(monomials_up_to(usize::MAX, u32::MAX), u128::MAX);
    }

    #[test]
    fn degree_and_monomials_at_and_past_their_limits() {
        assert!(check_degree("degree", 1, 32).is_ok());
        let e = check_degree("degree", 1, 33).unwrap_err().to_string();
        assert!(
            e.contains("degree") && e.contains("33 degree; at most 32"),
            "{e}"
        );
        // C(n + 4, n) monomials for degree 3: n = 36 gives 91390, n = 37 gives 101270.
        assert!(check_degree("n", 36, 3).is_ok());
        let e = check_degree("n", 37, 3).unwrap_err().to_string();
        assert!(
            e.contains("101270 value-function monomials; at most 100000"),
            "{e}"
        );
    }
}
