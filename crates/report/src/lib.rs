//! The paper's figures as SVG (plotters) and the HTML report page.
//!
//! (skeleton: filled in by its issue)
