//! Stage `motions`: read the listed AT2 records, scale each to the target PGA, and write
//! `summary.parquet` and `records.parquet`. A missing record is an error naming it; only a
//! config that opts in (`synthetic_fallback = true`, as the shipped one does) runs on the
//! synthetic stand-in set, and only when none of its records is present.

use super::Outcome;
use anyhow::{Context, bail};
use motion::{Record, SyntheticSpec};
use pipeline::{Plan, RecordSelection};
use report::schema::{self, motions_records, motions_summary};
use serde_json::json;
use std::path::Path;
use tables::{Column, Table, write_parquet};

/// One record as the stage uses it.
struct Input {
    record: Record,
    source_file: String,
    sha256: String,
}

pub fn run(plan: &Plan, out: &Path) -> anyhow::Result<Outcome> {
    let m = &plan.motions;
    let mut notes = Vec::new();
    let mut inputs = Vec::new();
    let mut missing = Vec::new();
    for name in &m.records {
        let path = m.dir.join(name);
        if !path.is_file() {
            missing.push(name.clone());
            continue;
        }
        let bytes = std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
        let record = motion::parse_at2(&bytes, &path.display().to_string())?;
        inputs.push(Input {
            record,
            source_file: format!("{}/{}", m.dir_as_written.trim_end_matches('/'), name),
            sha256: pipeline::sha256_hex(&bytes),
        });
    }
    let config = plan.config_path.display();
    if let RecordSelection::Pattern(p) = &m.selection
        && m.records.is_empty()
        && !m.synthetic_fallback
    {
        bail!(
            "{config}: [motions] records = \"{p}\" matches no file in {} (dir = \"{}\"): put the AT2 files \
             there or correct the pattern (it is matched against file names, case-sensitively)",
            m.dir.display(),
            m.dir_as_written
        );
    }
    if !missing.is_empty() && (!m.synthetic_fallback || !inputs.is_empty()) {
        bail!(
            "{config}: [motions] records: {} of {} are not in {} (dir = \"{}\"): {}. Put them there \
             (ground_motions/README.md says where PEER's records come from), or correct the names{}",
            missing.len(),
            m.records.len(),
            m.dir.display(),
            m.dir_as_written,
            missing.join(", "),
            if m.synthetic_fallback {
                " (the synthetic fallback applies only when none of the records is present)"
            } else {
                "; to run on the synthetic stand-in set when none is present, set synthetic_fallback = true"
            }
        );
    }
    let synthetic = inputs.is_empty();
    if synthetic {
        notes.push(format!(
            "none of the {} records of [motions] is in {} (synthetic_fallback = true): every result is \
             computed from the SYNTHETIC stand-in set (motion::SyntheticSpec::preset_set), not from the \
             paper's records; ground_motions/README.md says where to get them",
            m.records.len(),
            m.dir.display()
        ));
        for spec in SyntheticSpec::preset_set() {
            let record = motion::try_synthesize(&spec)?;
            let text = motion::write_at2(&record);
            // keep the generated record beside the tables, so it can be inspected or re-used
            let file = format!("{}.AT2", spec.name);
            pipeline::atomic_write(&out.join(&file), text.as_bytes())?;
            inputs.push(Input {
                record,
                source_file: format!("synthetic:{file}"),
                sha256: pipeline::sha256_hex(text.as_bytes()),
            });
        }
    }
    let g = plan.physics.g_mps2;
    let mut summary = SummaryColumns::default();
    let (mut rec_col, mut t_col, mut a_col) = (Vec::new(), Vec::new(), Vec::new());
    for inp in &inputs {
        let r = &inp.record;
        let scaled =
            r.scale_to_pga(m.target_pga_g, g).with_context(|| format!("scaling {}", inp.source_file))?;
        summary.push(inp, scaled.scale_factor, synthetic);
        for (i, a) in scaled.accel_mps2.iter().enumerate() {
            rec_col.push(r.name.clone());
            t_col.push(i as f64 * scaled.dt_s);
            a_col.push(*a);
        }
    }
    let n = inputs.len();
    write_parquet(&summary.into_table()?, &out.join(motions_summary::FILE))?;
    let records = Table::new()
        .with(schema::motions_records::RECORD, Column::Str(rec_col))?
        .with(schema::motions_records::T_S, Column::F64(t_col))?
        .with(schema::motions_records::ACCEL_MPS2, Column::F64(a_col))?;
    write_parquet(&records, &out.join(motions_records::FILE))?;
    Ok(Outcome {
        synthetic,
        notes,
        summary: json!({
            "records": inputs.iter().map(|i| i.record.name.clone()).collect::<Vec<_>>(),
            "missing": missing,
            "synthetic": synthetic,
            "target_pga_g": m.target_pga_g,
            "count": n,
        }),
    })
}

#[derive(Default)]
struct SummaryColumns {
    record: Vec<String>,
    source_file: Vec<String>,
    sha256: Vec<String>,
    event: Vec<String>,
    npts: Vec<i64>,
    dt_s: Vec<f64>,
    duration_s: Vec<f64>,
    pga_g: Vec<f64>,
    peak_time_s: Vec<f64>,
    scale_factor: Vec<f64>,
    synthetic: Vec<bool>,
}

impl SummaryColumns {
    fn push(&mut self, inp: &Input, scale_factor: f64, synthetic: bool) {
        let r = &inp.record;
        self.record.push(r.name.clone());
        self.source_file.push(inp.source_file.clone());
        self.sha256.push(inp.sha256.clone());
        self.event.push(r.header.event.clone());
        self.npts.push(r.npts() as i64);
        self.dt_s.push(r.dt_s());
        self.duration_s.push(r.duration_s());
        self.pga_g.push(r.pga_g());
        self.peak_time_s.push(r.peak().time_s);
        self.scale_factor.push(scale_factor);
        self.synthetic.push(synthetic);
    }

    fn into_table(self) -> Result<Table, tables::TableError> {
        Table::new()
            .with(schema::motions_summary::RECORD, Column::Str(self.record))?
            .with(schema::motions_summary::SOURCE_FILE, Column::Str(self.source_file))?
            .with(schema::motions_summary::SHA256, Column::Str(self.sha256))?
            .with(schema::motions_summary::EVENT, Column::Str(self.event))?
            .with(schema::motions_summary::NPTS, Column::I64(self.npts))?
            .with(schema::motions_summary::DT_S, Column::F64(self.dt_s))?
            .with(schema::motions_summary::DURATION_S, Column::F64(self.duration_s))?
            .with(schema::motions_summary::PGA_G, Column::F64(self.pga_g))?
            .with(schema::motions_summary::PEAK_TIME_S, Column::F64(self.peak_time_s))?
            .with(schema::motions_summary::SCALE_FACTOR, Column::F64(self.scale_factor))?
            .with(schema::motions_summary::SYNTHETIC, Column::Bool(self.synthetic))
    }
}
