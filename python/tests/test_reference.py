"""The paper's case from Python is the Rust library's response, bit for bit."""

import numpy as np

import geardyn
from conftest import PAPER_TOML


def test_paper_case_equals_the_rust_response_bit_for_bit(rust_reference):
    names = (rust_reference / "columns.txt").read_text().split()
    assert names == geardyn.COLUMN_NAMES
    columns = np.fromfile(rust_reference / "columns.f64", dtype="<f8").reshape(-1, len(names))
    impacts = np.fromfile(rust_reference / "impacts.f64", dtype="<f8").reshape(-1, 3)
    stats = dict(line.split() for line in (rust_reference / "stats.txt").read_text().splitlines())

    response = geardyn.simulate(geardyn.Scenario.from_file(PAPER_TOML))
    assert len(response) == columns.shape[0] > 1000
    for j, name in enumerate(names):
        ours = np.asarray(response[name], dtype="<f8")
        # Bits, not values: equal NaNs and signed zeros count too.
        assert np.array_equal(ours.view("<u8"), columns[:, j].view("<u8")), name
    assert len(response.impacts) == impacts.shape[0] > 10
    assert np.array_equal(response.impacts["t"].view("<u8"), impacts[:, 0].view("<u8"))
    assert np.array_equal(response.impacts["flank"], impacts[:, 1].astype("i1"))
    assert np.array_equal(response.impacts["velocity"].view("<u8"), impacts[:, 2].view("<u8"))
    assert {k: str(v) for k, v in response.stats.items()} == stats


def test_the_paper_preset_is_the_paper_file():
    assert geardyn.Scenario.paper() == geardyn.Scenario.from_file(PAPER_TOML)
