//! The `imseg` command line.
fn main() {}
