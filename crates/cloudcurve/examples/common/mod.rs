//! Command-line and environment parsing shared by the examples.

/// The sizes given as arguments, or `default` when there are none.
pub fn sizes_from_args(default: &[usize]) -> Vec<usize> {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    if sizes.is_empty() {
        default.to_vec()
    } else {
        sizes
    }
}

/// The seed from the environment variable `SEED`, or `default` when it is unset or not a
/// number. (Each example compiles this module on its own; not all of them read a seed.)
#[allow(dead_code)]
pub fn seed_from_env(default: u64) -> u64 {
    std::env::var("SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}
