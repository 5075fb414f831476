//! `fdamp at2 info`.

use serde_json::json;
use std::path::PathBuf;
use std::process::ExitCode;

/// Print each file's header and measures; errors go to stderr and the other files still print.
pub fn info(files: &[PathBuf], as_json: bool) -> anyhow::Result<ExitCode> {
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
                    println!("{obj}");
                } else {
                    println!("{}", f.display());
                    println!("  title       {}", r.header.title);
                    println!("  event       {}", r.header.event);
                    println!("  units       {}", r.header.units);
                    println!("  npts        {}", r.npts());
                    println!("  dt_s        {}", r.dt_s());
                    println!("  duration_s  {}", r.duration_s());
                    println!(
                        "  pga_g       {} (signed peak {:+} at t = {} s)",
                        r.pga_g(),
                        peak.signed,
                        peak.time_s
                    );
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
