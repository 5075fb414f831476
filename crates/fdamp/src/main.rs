//! `fdamp`: the command-line face of the workspace.
fn main() {}
