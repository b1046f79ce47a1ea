//! A fit of in-memory columns (`pamkit.fit` in Python): the same model classes, column roles,
//! checks, model JSON and fit report as `pamkit fit KIND --log FILE`, with typed options
//! ([`FitOptions`]; from Python a dict through serde).

use crate::error::Error;
use crate::fit::{fit, Fit, FitData, FitKind, FitOptions};

/// Named columns in memory: `(name, values)`, one entry per column.
pub type Columns = [(String, Vec<f64>)];

/// Fits `kind` with `options` to the columns `data` (validated on `validate`, the same
/// columns, if given): the model, the fit report and the chart. Errors name the data as
/// `data` or `validate` and a row by its line in the same data written as CSV.
pub fn fit_columns(
    kind: FitKind,
    data: &Columns,
    validate: Option<&Columns>,
    options: &FitOptions,
) -> Result<Fit, Error> {
    options.validate()?;
    let train = FitData::from_columns(kind, options, "data", data)?;
    let validation = validate
        .map(|v| FitData::from_columns(kind, options, "validate", v))
        .transpose()?;
    fit(kind, options, &train, validation.as_ref())
}
