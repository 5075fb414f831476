//! Case grids of the paper's studies, fanned out on rayon, with normalisation and failures.
//!
//! (skeleton: filled in by its issue)
