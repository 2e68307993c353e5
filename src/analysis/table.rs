//! CSV files read back: the probes and profiles of finished runs, for plots and sweep results.

use crate::Real;
use anyhow::Context;
use std::path::Path;

/// A CSV file read back: header and rows of numbers.
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<Real>>,
}

impl Table {
    pub fn read(path: &Path) -> anyhow::Result<Table> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines.next().unwrap_or_default().split(',').map(str::to_string).collect();
        let rows =
            lines.map(|l| l.split(',').map(|v| v.parse::<Real>().unwrap_or(Real::NAN)).collect()).collect();
        Ok(Table { header, rows })
    }

    pub fn column(&self, name: &str) -> Option<Vec<Real>> {
        let k = self.header.iter().position(|h| h == name)?;
        Some(self.rows.iter().map(|r| r.get(k).copied().unwrap_or(Real::NAN)).collect())
    }

    /// The rows whose `column` equals `value` (to 1e-9).
    pub fn rows_where(&self, column: &str, value: Real) -> Table {
        let k = self.header.iter().position(|h| h == column);
        let rows =
            self.rows.iter().filter(|r| k.and_then(|k| r.get(k)).is_some_and(|v| (v - value).abs() < 1e-9));
        Table { header: self.header.clone(), rows: rows.cloned().collect() }
    }

    /// (x, y) pairs of two columns.
    pub fn xy(&self, x: &str, y: &str) -> Vec<(Real, Real)> {
        match (self.column(x), self.column(y)) {
            (Some(a), Some(b)) => {
                a.into_iter().zip(b).filter(|(a, b)| a.is_finite() && b.is_finite()).collect()
            }
            _ => vec![],
        }
    }
}
