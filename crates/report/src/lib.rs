//! The paper's figures as SVG and the HTML page that gathers them.
//!
//! **For**: reading the stages' tables and drawing Figs 3–11 with plotters (SVG backend), and
//! `report.html` with captions, provenance and headline numbers.
//!
//! **Not for**: computing results (every number drawn comes from a table) or writing tables.
