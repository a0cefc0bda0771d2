//! The response files read back exactly: every CSV value parses to the same `f64`, bit for
//! bit, in a file long enough to span many of the writer's chunks.

use geardyn::pair::{COLUMN_NAMES, CSV_HEADER};
use geardyn::{ContactState, CoulombFriction, GearPair, Response, Sample, Simulation};

/// A response with awkward values in every column: subnormals, signed zeros, the extremes,
/// non-finite values and pseudo-random bit patterns (a fixed xorshift sequence).
fn awkward_response(rows: usize) -> Response {
    let specials = [
        0.0,
        -0.0,
        f64::MIN_POSITIVE,
        -f64::MIN_POSITIVE / 3.0,
        5e-324,
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        1.0 / 3.0,
        -2.5e-6,
        1e21,
        1e-7,
        123456789012345680.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    let mut r = Response::new(1.0);
    for i in 0..rows {
        let mut s = Sample::default();
        for (j, name) in COLUMN_NAMES.iter().enumerate() {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let value = if (i + j) % 3 == 0 {
                specials[(i * 7 + j) % specials.len()]
            } else {
                f64::from_bits(state)
            };
            if *name == "contact" {
                assert!(s.set(name, [0.0, 1.0, -1.0, 2.0][(i + j) % 4]));
            } else {
                assert!(s.set(name, value));
            }
        }
        r.push(&s);
    }
    r
}

/// Parses the CSV text and checks every value against the response's columns.
fn assert_reads_back(r: &Response, text: &str) {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    let mut rows = 0;
    for (i, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').collect();
        assert_eq!(fields.len(), COLUMN_NAMES.len(), "row {i}: {line}");
        for (name, field) in COLUMN_NAMES.iter().zip(&fields) {
            let read: f64 = field
                .parse()
                .unwrap_or_else(|e| panic!("{name} {field:?}: {e}"));
            let want = match r.column(name) {
                Some(column) => column[i],
                None => f64::from(r.contact()[i].code()),
            };
            // NaN has no single bit pattern to come back to; every other value must.
            assert!(
                read.to_bits() == want.to_bits() || (read.is_nan() && want.is_nan()),
                "row {i}, {name}: wrote {want:e}, read {field}"
            );
        }
        rows += 1;
    }
    assert_eq!(rows, r.len());
}

#[test]
fn csv_values_read_back_bit_for_bit() {
    // 5000 rows: a few dozen of the writer's 64 kB chunks.
    let r = awkward_response(5000);
    let mut out = Vec::new();
    r.write_csv_to(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert_reads_back(&r, &text);
    // The contact codes are those `ContactState::code` documents.
    assert!(r.contact().contains(&ContactState::Coast));
}

#[test]
fn csv_of_a_simulation_reads_back_bit_for_bit() {
    let pair = GearPair::builder()
        .friction(CoulombFriction::paper())
        .build()
        .unwrap();
    let r = pair.simulate(&Simulation::new(0.01)).unwrap();
    let dir = std::env::temp_dir().join(format!("geardyn-output-{}", std::process::id()));
    let path = dir.join("response.csv");
    r.write_csv(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_reads_back(&r, &text);
}
