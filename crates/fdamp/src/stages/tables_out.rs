//! Shared pieces of the stages' table writing.

use anyhow::Result;
use report::schema::{self, failures};
use std::path::Path;
use sweep::Failure;
use tables::{Column, Table, write_parquet};

/// `failures.parquet`'s table: one row per failed case (`case_index`, `case`, `error`).
pub fn failures_table(failures: &[Failure]) -> Result<Table> {
    Ok(Table::new()
        .with(schema::failures::CASE_INDEX, Column::I64(failures.iter().map(|f| f.index as i64).collect()))?
        .with(schema::failures::CASE, Column::Str(failures.iter().map(|f| f.case.clone()).collect()))?
        .with(schema::failures::ERROR, Column::Str(failures.iter().map(|f| f.error.to_string()).collect()))?)
}

/// Write `failures.parquet` (a [`failures_table`]) into `dir`; written even when empty, so
/// readers can rely on it.
pub fn write_failures(dir: &Path, failures: &Table) -> Result<()> {
    write_parquet(failures, &dir.join(failures::FILE))?;
    Ok(())
}

/// Notes for failures (a [`failures_table`]): a count and the first few.
pub fn failure_notes(label: &str, failures: &Table) -> Result<Vec<String>> {
    if failures.rows() == 0 {
        return Ok(vec![]);
    }
    let (case, error) = (failures.strs(schema::failures::CASE)?, failures.strs(schema::failures::ERROR)?);
    let mut notes = vec![format!("{label}: {} cases failed (see failures.parquet)", failures.rows())];
    for (c, e) in case.iter().zip(error).take(3) {
        notes.push(format!("  {c}: {e}"));
    }
    Ok(notes)
}

/// A column builder: `col(&rows, |r| r.x)`.
pub fn f64s<R>(rows: &[(usize, R)], f: impl Fn(&R) -> f64) -> Column {
    Column::F64(rows.iter().map(|(_, r)| f(r)).collect())
}
/// Integer column.
pub fn i64s<R>(rows: &[(usize, R)], f: impl Fn(&R) -> i64) -> Column {
    Column::I64(rows.iter().map(|(_, r)| f(r)).collect())
}
/// String column.
pub fn strs<R>(rows: &[(usize, R)], f: impl Fn(&R) -> String) -> Column {
    Column::Str(rows.iter().map(|(_, r)| f(r)).collect())
}
/// Boolean column.
pub fn bools<R>(rows: &[(usize, R)], f: impl Fn(&R) -> bool) -> Column {
    Column::Bool(rows.iter().map(|(_, r)| f(r)).collect())
}
