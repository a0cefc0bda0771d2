//! The random-input campaign: hostile builder and `Simulation` settings, mutated scenario
//! files (one value at a time, and whole-text mutations of the loader's input), random ODE
//! problems and analysis calls. Every case is answered: no panic, no `Ok` holding a
//! non-finite value, no error message of 300 characters or more or naming an unknown
//! parameter, no case over 10 s, no allocation over 2 GB.
//!
//! A few hundred cases per category run in the normal suite. The full campaign (1e5 cases
//! per category, `CAMPAIGN_CASES` to change it) is ignored there:
//!
//! ```sh
//! cargo test --release --all-features --test campaign -- --ignored --nocapture --test-threads 1
//! ```
//!
//! It prints, per category, the cases run, the wall time, the slowest case, the longest
//! error message and the peak of live heap bytes (a counting global allocator).

mod analysis;
mod ode;
mod pair;
#[cfg(feature = "serde")]
mod scenario;
mod tally;

/// Cases per category in the normal suite.
pub const CI_CASES: u64 = 300;

/// Cases per category in the ignored campaign, unless `CAMPAIGN_CASES` says otherwise.
pub fn campaign_cases() -> u64 {
    std::env::var("CAMPAIGN_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100_000)
}
