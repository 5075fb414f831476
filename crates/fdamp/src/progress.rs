//! Progress bars for the sweeps' progress events, on stderr (indicatif draws nothing when it is
//! not a terminal). The library reports; this binary draws.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::sync::Mutex;
use sweep::Progress;

/// The bar of the sweep that runs (one at a time).
static BAR: Mutex<Option<ProgressBar>> = Mutex::new(None);

/// Draw one progress event: pass `&progress::draw` to the sweeps.
pub fn draw(event: Progress<'_>) {
    let mut bar = BAR.lock().unwrap_or_else(|e| e.into_inner());
    match event {
        Progress::Started { label, total } => {
            let b = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
            if let Ok(style) =
                ProgressStyle::with_template("{prefix:>18} {bar:40} {pos}/{len} {msg}, {per_sec}, eta {eta}")
            {
                b.set_style(style);
            }
            b.set_prefix(label.to_string());
            b.set_message(if label.contains("bare") { "records" } else { "cases" });
            if let Some(old) = bar.replace(b) {
                old.finish_and_clear();
            }
        }
        Progress::Advanced { done, .. } => {
            if let Some(b) = bar.as_ref() {
                b.inc(done as u64);
            }
        }
        Progress::Finished { .. } => {
            if let Some(b) = bar.take() {
                b.finish_and_clear();
            }
        }
    }
}
