//! Newmark's average-acceleration method for the building (placeholder).
