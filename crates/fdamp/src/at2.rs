//! `fdamp at2 info` and `fdamp at2 synth`.

use serde_json::json;
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// Print each file's header and measures; errors go to stderr and the other files still print.
pub fn info(files: &[PathBuf], as_json: bool) -> anyhow::Result<ExitCode> {
    let mut out = std::io::stdout().lock();
    let mut failed = 0;
    for f in files {
        match motion::read_at2(f) {
            Ok(r) => {
                let peak = r.peak();
                if as_json {
                    let obj = json!({
                        "file": f.display().to_string(),
                        "title": r.header.title,
                        "event": r.header.event,
                        "units": r.header.units,
                        "npts": r.npts(),
                        "dt_s": r.dt_s(),
                        "duration_s": r.duration_s(),
                        "pga_g": r.pga_g(),
                        "peak_time_s": peak.time_s,
                    });
                    writeln!(out, "{obj}")?;
                } else {
                    writeln!(out, "{}", f.display())?;
                    writeln!(out, "  title       {}", r.header.title)?;
                    writeln!(out, "  event       {}", r.header.event)?;
                    writeln!(out, "  units       {}", r.header.units)?;
                    writeln!(out, "  npts        {}", r.npts())?;
                    writeln!(out, "  dt_s        {}", r.dt_s())?;
                    writeln!(out, "  duration_s  {}", r.duration_s())?;
                    writeln!(
                        out,
                        "  pga_g       {} (signed peak {:+} at t = {} s)",
                        r.pga_g(),
                        peak.signed,
                        peak.time_s
                    )?;
                }
            }
            Err(e) => {
                failed += 1;
                eprintln!("error: {e}");
            }
        }
    }
    Ok(if failed == 0 { ExitCode::SUCCESS } else { ExitCode::FAILURE })
}

/// Write `count` synthetic records into `out`: the four presets in turn, each with its own seed
/// (`seed` + index), named `SUITE<index>_<preset>.AT2` — a record suite for studies that outgrow
/// the paper's four records (`[motions] dir = OUT, records = "*.AT2"`).
pub fn synth(count: usize, out: &std::path::Path, seed: u64) -> anyhow::Result<ExitCode> {
    use anyhow::Context;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let presets = motion::SyntheticSpec::preset_set();
    let width = count.max(1).to_string().len().max(3);
    for i in 0..count {
        let mut spec = presets[i % presets.len()].clone();
        spec.seed = seed.wrapping_add(i as u64);
        let kind = spec.name.split_once('_').map_or(spec.name.clone(), |(_, rest)| rest.to_string());
        spec.name = format!("SUITE{i:0width$}_{kind}");
        let record = motion::try_synthesize(&spec).with_context(|| format!("record {}", spec.name))?;
        let path = out.join(format!("{}.AT2", spec.name));
        std::fs::write(&path, motion::write_at2(&record))
            .with_context(|| format!("writing {}", path.display()))?;
    }
    eprintln!("wrote {count} synthetic records to {}", out.display());
    Ok(ExitCode::SUCCESS)
}
