//! Units as column names carry them: the suffix after the last underscore (`x_m`, `p_l_bar`,
//! `u_l_v`, `force_n`). A leaf module: logs, tables, fits and plots all read units here.

/// The unit suffix of a column name (`p_l_bar` -> `bar`), or the whole name.
pub fn unit_of(column: &str) -> &str {
    column.rsplit_once('_').map_or(column, |(_, u)| u)
}

#[cfg(test)]
mod tests {
    use super::unit_of;

    #[test]
    fn the_unit_is_the_suffix_after_the_last_underscore() {
        assert_eq!(unit_of("p_l_bar"), "bar");
        assert_eq!(unit_of("x_m"), "m");
        assert_eq!(unit_of("time"), "time");
    }
}
