//! The paper's figures as SVG and the HTML page that gathers them.
//!
//! **For**: reading the stages' tables into plain typed rows ([`data`]), drawing Figs 3–11 with
//! plotters' SVG backend ([`figures`]: one function per figure, stable file names), and writing
//! `report.html` ([`page`]): every figure inline, captions, provenance and headline numbers,
//! readable offline as a single file.
//!
//! **Not for**: computing results (every number drawn comes from a table; the only arithmetic
//! here is choosing extremes for the headline table and thinning long series for drawing), or
//! writing tables. It does not know the pipeline's configuration types either: the `report`
//! stage of the `fdamp` binary passes the slices to draw and the provenance as plain values.
//!
//! Each figure is one SVG file made of panels; each panel is a `<g class="panel">` holding
//! plotters' chart (axes, curves, markers) and, drawn by this crate, its legend
//! (`<g class="legend">`) and the dashed reference line at normalised = 1
//! (`<line class="reference">`). Points that did not reach a steady state are hollow circles on
//! their curve; failed cases (no value) are filled triangles on the bottom axis.

pub mod data;
mod error;
pub mod figures;
pub mod page;
pub mod schema;

pub use error::ReportError;
