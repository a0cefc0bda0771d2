//! The scenario loader on arbitrary text: an error or a pair and a run that are answered
//! at once (a short, bounded run), never a panic, an abort or a non-finite sample.
#![no_main]

use geardyn::Scenario;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let scenario = match Scenario::from_toml(text) {
        Ok(s) => s,
        Err(e) => {
            assert!(e.to_string().len() < 300, "{e}");
            return;
        }
    };
    let (Ok(pair), Ok(sim)) = (scenario.pair(), scenario.simulation()) else {
        return;
    };
    let t_end = sim.get_t_end().min(1e-3);
    let sim = sim.t_end(t_end).max_steps(20_000);
    match pair.simulate(&sim) {
        Ok(r) => {
            for s in r.samples() {
                assert_eq!(s.first_non_finite(), None, "t = {}", s.t);
            }
        }
        Err(e) => assert!(e.to_string().len() < 300, "{e}"),
    }
});
