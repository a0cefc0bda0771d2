//! The campaign's bookkeeping: a counting global allocator for the peak of live heap
//! bytes, and a tally per category of the slowest case, the longest message and each
//! finding (a panic, a non-finite `Ok`, a long message, an unknown name, a slow case).

use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;
use std::alloc::{GlobalAlloc, Layout, System};
use std::panic::AssertUnwindSafe;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// The system allocator, counting the live bytes and their peak.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// No case may take longer \[s\].
const MAX_SECONDS: f64 = 10.0;
/// No allocation may go above \[bytes\].
const MAX_BYTES: usize = 2 << 30;
/// Error messages must be shorter \[bytes\].
pub const MAX_MESSAGE: usize = 300;

/// What one case answered.
pub enum Outcome {
    /// An `Ok` whose values were all checked finite, or an error that passed its checks.
    Answered,
    /// An error message (its length is tallied and checked).
    Message(String),
    /// Something the crate promises never to do.
    Finding(String),
}

/// The tally of one category.
pub struct Tally {
    name: &'static str,
    cases: u64,
    errors: u64,
    slowest: (Duration, String),
    longest: (usize, String),
    peak: usize,
    findings: Vec<String>,
    started: Instant,
}

impl Tally {
    fn new(name: &'static str) -> Self {
        Tally {
            name,
            cases: 0,
            errors: 0,
            slowest: (Duration::ZERO, String::new()),
            longest: (0, String::new()),
            peak: 0,
            findings: Vec::new(),
            started: Instant::now(),
        }
    }

    fn record(&mut self, case: &str, outcome: std::thread::Result<Outcome>, took: Duration) {
        self.cases += 1;
        if took > self.slowest.0 {
            self.slowest = (took, case.to_string());
        }
        if took.as_secs_f64() > MAX_SECONDS {
            self.findings
                .push(format!("{:.1} s: {case}", took.as_secs_f64()));
        }
        match outcome {
            Ok(Outcome::Answered) => {}
            Ok(Outcome::Message(m)) => {
                self.errors += 1;
                if m.len() > self.longest.0 {
                    self.longest = (m.len(), m.clone());
                }
                if m.len() >= MAX_MESSAGE {
                    self.findings.push(format!("{} bytes: {case}", m.len()));
                }
            }
            Ok(Outcome::Finding(f)) => self.findings.push(format!("{f}: {case}")),
            Err(p) => {
                let what = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                self.findings.push(format!("panic {what}: {case}"));
            }
        }
    }

    /// Prints the figures and fails on any finding.
    fn finish(self) {
        let cut = |s: &str| s.chars().take(400).collect::<String>();
        println!(
            "[{}] {} cases ({} errors) in {:.1} s; slowest {:.3} s: {}; longest message {} bytes: {}; peak live heap {:.1} MB",
            self.name,
            self.cases,
            self.errors,
            self.started.elapsed().as_secs_f64(),
            self.slowest.0.as_secs_f64(),
            cut(&self.slowest.1),
            self.longest.0,
            cut(&self.longest.1),
            self.peak as f64 / 1e6,
        );
        for f in self.findings.iter().take(20) {
            println!("[{}] FINDING {}", self.name, cut(f));
        }
        assert!(
            self.findings.is_empty(),
            "[{}] {} findings",
            self.name,
            self.findings.len()
        );
        assert!(self.peak <= MAX_BYTES, "peak {} bytes", self.peak);
    }
}

/// Runs `cases` cases drawn from `strategy` (without shrinking: every finding is kept),
/// each answered by `check`, and fails on any finding.
pub fn run<S: Strategy>(
    name: &'static str,
    cases: u64,
    strategy: S,
    check: impl Fn(&S::Value) -> Outcome,
) where
    S::Value: std::fmt::Debug,
{
    let mut runner = TestRunner::deterministic();
    let mut tally = Tally::new(name);
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    for _ in 0..cases {
        let value = strategy.new_tree(&mut runner).unwrap().current();
        let before = LIVE.load(Ordering::Relaxed);
        PEAK.store(before, Ordering::Relaxed);
        let start = Instant::now();
        let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| check(&value)));
        let took = start.elapsed();
        tally.peak = tally.peak.max(PEAK.load(Ordering::Relaxed));
        tally.record(&format!("{value:?}"), outcome, took);
    }
    std::panic::set_hook(hook);
    tally.finish();
}

/// A hostile number: log-uniform magnitude over the `f64` range with either sign, or a
/// special value.
pub fn hostile() -> impl Strategy<Value = f64> + Clone {
    use proptest::prelude::*;
    prop_oneof![
        3 => (-1074.0..1024.0f64, any::<bool>()).prop_map(|(e, neg)| {
            let x = 2f64.powf(e);
            if neg { -x } else { x }
        }),
        1 => prop::sample::select(vec![
            0.0, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, f64::MIN,
            f64::MIN_POSITIVE, 5e-324, f64::EPSILON, 1.0, -1.0,
        ]),
    ]
}

/// The default `value` most of the time, a hostile value otherwise.
pub fn or_hostile(value: f64) -> impl Strategy<Value = f64> + Clone {
    use proptest::prelude::*;
    prop_oneof![3 => Just(value), 1 => hostile()]
}

/// `Some(column)` when the debug form of an `Ok` value shows a non-finite number.
pub fn non_finite_in<T: std::fmt::Debug>(value: &T) -> Option<String> {
    let s = format!("{value:?}");
    let bad = s
        .split(|c: char| !c.is_ascii_alphanumeric())
        .any(|w| w == "NaN" || w == "inf");
    bad.then(|| s.chars().take(200).collect())
}
