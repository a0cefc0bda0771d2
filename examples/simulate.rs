//! Runs one scenario file and writes its response as CSV, or as a NumPy `.npy` structured
//! array (named columns, read with `numpy.load`) if the output file ends in `.npy`.
//!
//! ```sh
//! cargo run --release --example simulate -- examples/scenarios/paper.toml out/paper.csv
//! cargo run --release --example simulate -- examples/scenarios/paper.toml out/paper.npy
//! ```
//!
//! The scenario format (TOML, SI units) is documented on `geardyn::Scenario`; the paper's
//! idling case is in `examples/scenarios/paper.toml`. The CSV columns start with
//! `t,dte,dte_rate,theta_g,omega_g,x_p,x_g,y_p,y_g,force_drive,force_coast,k_drive,k_coast`.

use geardyn::{Flank, Scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [scenario_path, out_path] = args.as_slice() else {
        eprintln!("usage: simulate SCENARIO.toml OUT.csv|OUT.npy");
        eprintln!("example: simulate examples/scenarios/paper.toml out/paper.csv");
        std::process::exit(2);
    };
    // Errors are turned into their messages, which name the file, key or value at fault.
    let scenario = Scenario::from_file(scenario_path).map_err(|e| e.to_string())?;
    let pair = scenario.pair().map_err(|e| e.to_string())?;
    let sim = scenario.simulation().map_err(|e| e.to_string())?;
    let started = std::time::Instant::now();
    let response = pair.simulate(&sim).map_err(|e| e.to_string())?;
    let elapsed = started.elapsed();
    let npy = std::path::Path::new(out_path)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("npy"));
    let writing = std::time::Instant::now();
    if npy {
        response.write_npy(out_path).map_err(|e| e.to_string())?;
    } else {
        response.write_csv(out_path).map_err(|e| e.to_string())?;
    }
    let written = writing.elapsed();
    println!(
        "simulated {} s of {scenario_path} in {:.1} ms ({} steps, {} rejected, {} rhs evaluations)",
        sim.get_t_end() - sim.get_t_start(),
        elapsed.as_secs_f64() * 1e3,
        response.stats().accepted,
        response.stats().rejected,
        response.stats().rhs_evals
    );
    println!(
        "impacts: {} on the drive flank, {} on the coast flank",
        response.impacts_on(Flank::Drive).count(),
        response.impacts_on(Flank::Coast).count()
    );
    println!(
        "wrote {} rows to {out_path} in {:.1} ms",
        response.len(),
        written.as_secs_f64() * 1e3
    );
    Ok(())
}
