//! Writes the response of a scenario file as raw binary, bit for bit, so that another
//! language can compare its own run of the same case exactly (the Python package's test
//! of the paper case does).
//!
//! ```sh
//! cargo run --release --example reference_response -- examples/scenarios/paper.toml out/reference
//! ```
//!
//! Writes into the output folder:
//! - `columns.f64`: the samples, row-major, one little-endian `f64` per column in the
//!   order of `columns.txt` (`contact` as its code 0, 1, -1 or 2);
//! - `impacts.f64`: one row `t, flank (+1 drive, -1 coast), velocity` per impact;
//! - `columns.txt`: the column names, one a line; `stats.txt`: `name value` lines of the
//!   solver statistics.

use std::io::Write;

use geardyn::pair::COLUMN_NAMES;
use geardyn::{Flank, Scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [scenario_path, out] = args.as_slice() else {
        eprintln!("usage: reference_response SCENARIO.toml OUT_DIR");
        std::process::exit(2);
    };
    let scenario = Scenario::from_file(scenario_path).map_err(|e| e.to_string())?;
    let pair = scenario.pair().map_err(|e| e.to_string())?;
    let response = pair
        .simulate(&scenario.simulation().map_err(|e| e.to_string())?)
        .map_err(|e| e.to_string())?;
    let dir = std::path::Path::new(out);
    std::fs::create_dir_all(dir)?;

    let mut columns = Vec::with_capacity(response.len() * COLUMN_NAMES.len() * 8);
    for i in 0..response.len() {
        for &name in COLUMN_NAMES {
            let value = match response.column(name) {
                Some(column) => column[i],
                None => f64::from(response.contact()[i].code()),
            };
            columns.extend_from_slice(&value.to_le_bytes());
        }
    }
    std::fs::write(dir.join("columns.f64"), columns)?;
    let mut impacts = Vec::new();
    for impact in response.impacts() {
        let flank = if impact.flank == Flank::Drive {
            1.0
        } else {
            -1.0
        };
        for v in [impact.t, flank, impact.velocity] {
            impacts.extend_from_slice(&f64::to_le_bytes(v));
        }
    }
    std::fs::write(dir.join("impacts.f64"), impacts)?;
    std::fs::write(dir.join("columns.txt"), COLUMN_NAMES.join("\n") + "\n")?;
    let s = response.stats();
    let mut stats = std::fs::File::create(dir.join("stats.txt"))?;
    for (name, value) in [
        ("rhs_evals", s.rhs_evals),
        ("steps", s.steps),
        ("accepted", s.accepted),
        ("rejected", s.rejected),
        ("events", s.events),
    ] {
        writeln!(stats, "{name} {value}")?;
    }
    println!(
        "wrote {} samples and {} impacts of {scenario_path} to {}",
        response.len(),
        response.impacts().len(),
        dir.display()
    );
    Ok(())
}
