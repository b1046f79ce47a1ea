//! The sweep's report: what was sampled, one row per sample, the failures with their reasons,
//! the statistics per figure and the fraction of samples meeting each target. Every figure is
//! recomputed from the rows ([`Report::from_rows`]), so the merge of a sweep's shards
//! ([`merge`]) is the report of the single run, bit for bit.

use crate::error::Error;
use crate::robustness::figures::FigureStats;
use crate::robustness::targets::{targets_for, TargetResult};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// What a sweep ran: equal in every shard of one sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepSpec {
    /// Rig name.
    pub rig: String,
    /// Scenario name.
    pub scenario: String,
    /// Controller name.
    pub controller: String,
    /// Samples in the whole sweep (over all shards).
    pub samples: u64,
    /// Seed of the sample generators.
    pub seed: u64,
    /// Simulated time per run, s.
    pub duration_s: f64,
    /// Sample time, s.
    pub sample_time_s: f64,
    /// The rig file, if any.
    pub rig_file: Option<String>,
    /// The force model and report files, if any.
    pub force_fit: Option<[String; 2]>,
    /// The `--spread` arguments as parsed, `FIELD=PERCENT`.
    pub spreads: Vec<String>,
    /// Names of the drawn parameters (the rows' `parameters`).
    pub parameter_names: Vec<String>,
    /// The plant file the samples are drawn about (`--plant-file`), if not the rig file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plant_file: Option<String>,
    /// The tuned file of the controller (`--tuned`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuned: Option<String>,
}

/// One sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SampleRow {
    /// Index in the sweep, `0..samples`.
    pub index: u64,
    /// The drawn parameters, in [`SweepSpec::parameter_names`] order.
    pub parameters: Vec<f64>,
    /// The run's figures (empty for a failure).
    pub figures: BTreeMap<String, f64>,
    /// Why the sample failed (invalid parameters, a divergence, an error), if it did.
    pub failure: Option<String>,
}

/// A failed sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// Its index.
    pub index: u64,
    /// Why.
    pub reason: String,
}

/// The worst sample by a figure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Worst {
    /// Its index.
    pub index: u64,
    /// The figure it is worst in.
    pub figure: String,
    /// Its value.
    pub value: f64,
}

/// `K/N`: the samples `i` with `i % N == K - 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// `K`, from 1.
    pub k: u64,
    /// `N`.
    pub n: u64,
}

impl Shard {
    /// Parses `K/N` with `1 <= K <= N`.
    pub fn parse(text: &str) -> Result<Shard, Error> {
        let bad = || Error::invalid("shard", format!("`{text}` is not K/N with 1 <= K <= N"));
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (k, n): (u64, u64) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// The sample indices of this shard among `samples`.
    pub fn indices(self, samples: u64) -> impl Iterator<Item = u64> {
        (self.k - 1..samples).step_by(self.n as usize)
    }
}

/// The report JSON of a sweep or of one shard.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// What was sampled.
    pub spec: SweepSpec,
    /// The shard this report covers (`null`: the whole sweep).
    pub shard: Option<Shard>,
    /// Samples in this report.
    pub samples: u64,
    /// The failed samples.
    pub failures: Vec<Failure>,
    /// Statistics per figure over the successful samples.
    pub figures: BTreeMap<String, FigureStats>,
    /// The scenario's targets and the fraction of samples meeting each.
    pub targets: Vec<TargetResult>,
    /// The fraction of samples meeting every target at once (`null` without targets).
    pub all_targets_fraction: Option<f64>,
    /// The worst sample by the moving error (or the largest position error).
    pub worst: Option<Worst>,
    /// One row per sample, by index.
    pub rows: Vec<SampleRow>,
}

/// The figure by which the worst sample is chosen, where the rows have it.
fn worst_figure(rows: &[SampleRow]) -> &'static str {
    let moving = "phases.max_error_moving_m";
    if rows.iter().any(|r| r.figures.contains_key(moving)) {
        moving
    } else {
        "tracking.position_max_abs_m"
    }
}

impl Report {
    /// The report of `rows` (sorted here by index).
    pub fn from_rows(spec: SweepSpec, shard: Option<Shard>, mut rows: Vec<SampleRow>) -> Report {
        rows.sort_by_key(|r| r.index);
        let ok: Vec<&SampleRow> = rows.iter().filter(|r| r.failure.is_none()).collect();
        let names: std::collections::BTreeSet<&String> =
            ok.iter().flat_map(|r| r.figures.keys()).collect();
        let figures = names
            .into_iter()
            .filter_map(|name| {
                let values: Vec<f64> = ok
                    .iter()
                    .filter_map(|r| r.figures.get(name))
                    .copied()
                    .collect();
                FigureStats::of(&values).map(|s| (name.clone(), s))
            })
            .collect();
        let total = rows.len().max(1) as f64;
        let targets = targets_for(&spec.scenario);
        let meets = |r: &SampleRow, t: &crate::robustness::targets::Target| {
            r.figures.get(t.figure).is_some_and(|v| t.met_by(*v))
        };
        let results = targets
            .iter()
            .map(|t| {
                let met = ok.iter().filter(|r| meets(r, t)).count();
                TargetResult {
                    figure: t.figure.into(),
                    comparison: if t.strict { "<" } else { "<=" }.into(),
                    limit: t.limit,
                    source: t.source.into(),
                    met,
                    fraction_met: met as f64 / total,
                }
            })
            .collect();
        let all = (!targets.is_empty()).then(|| {
            ok.iter()
                .filter(|r| targets.iter().all(|t| meets(r, t)))
                .count() as f64
                / total
        });
        let by = worst_figure(&rows);
        let worst = ok
            .iter()
            .filter_map(|r| r.figures.get(by).map(|v| (r.index, *v)))
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
            .map(|(index, value)| Worst {
                index,
                figure: by.into(),
                value,
            });
        let failures = rows
            .iter()
            .filter_map(|r| {
                r.failure.as_ref().map(|reason| Failure {
                    index: r.index,
                    reason: reason.clone(),
                })
            })
            .collect();
        Report {
            spec,
            shard,
            samples: rows.len() as u64,
            failures,
            figures,
            targets: results,
            all_targets_fraction: all,
            worst,
            rows,
        }
    }

    /// Reads a report (a shard's) written by `pamkit robustness`.
    pub fn read(path: &Path) -> Result<Report, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        serde_json::from_str(&text).map_err(|e| Error::json(path, &e))
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("the report serialises")
    }
}

/// The whole sweep's report from its shards' (`paths` name them in errors): the same sweep,
/// every shard of it once, every sample once.
pub fn merge(reports: Vec<Report>, paths: &[String]) -> Result<Report, Error> {
    let first = reports
        .first()
        .ok_or_else(|| Error::invalid("merge", "no shard reports given"))?;
    let spec = first.spec.clone();
    let n = first.shard.map_or(1, |s| s.n);
    let mut seen = vec![None::<usize>; n as usize];
    for (j, r) in reports.iter().enumerate() {
        let name = &paths[j];
        if r.spec != spec {
            return Err(Error::invalid(
                name,
                format!(
                    "belongs to another sweep than {} (its spec differs)",
                    paths[0]
                ),
            ));
        }
        let shard = r.shard.ok_or_else(|| {
            Error::invalid(name, "is a whole sweep's report, not a shard (--shard K/N)")
        })?;
        if shard.n != n {
            return Err(Error::invalid(
                name,
                format!("is shard {}/{}, the others are of {n}", shard.k, shard.n),
            ));
        }
        if let Some(other) = seen[shard.k as usize - 1].replace(j) {
            return Err(Error::invalid(
                name,
                format!("shard {}/{n} is also {}", shard.k, paths[other]),
            ));
        }
        let expected: Vec<u64> = shard.indices(spec.samples).collect();
        let got: Vec<u64> = r.rows.iter().map(|row| row.index).collect();
        if got != expected {
            return Err(Error::invalid(
                name,
                format!(
                    "shard {}/{n} does not hold its samples {}",
                    shard.k, "i % N == K - 1"
                ),
            ));
        }
    }
    if let Some(k) = seen.iter().position(Option::is_none) {
        return Err(Error::invalid(
            "merge",
            format!("shard {}/{n} is missing", k + 1),
        ));
    }
    let rows = reports.into_iter().flat_map(|r| r.rows).collect();
    Ok(Report::from_rows(spec, None, rows))
}
