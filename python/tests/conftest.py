"""Shared fixtures of the geardyn Python tests."""

import os
import pathlib
import shutil
import subprocess

import pytest

import geardyn

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAPER_TOML = ROOT / "examples" / "scenarios" / "paper.toml"


@pytest.fixture(scope="session")
def short():
    """The paper's case, shortened to 0.05 s (enough for impacts on both flanks)."""
    return geardyn.Scenario.paper().replace({"run.t_end": 0.05})


@pytest.fixture(scope="session")
def rust_reference(tmp_path_factory):
    """The folder of the Rust library's own run of examples/scenarios/paper.toml, written
    by `examples/reference_response.rs`: `$GEARDYN_REFERENCE_DIR` when set (as `.ci/run`
    does), else written here with cargo (skipped without cargo)."""
    given = os.environ.get("GEARDYN_REFERENCE_DIR")
    if given:
        return pathlib.Path(given)
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("no GEARDYN_REFERENCE_DIR and no cargo to write the Rust reference")
    out = tmp_path_factory.mktemp("rust-reference")
    subprocess.run(
        [cargo, "run", "--quiet", "--profile", "test", "--example", "reference_response",
         "--", str(PAPER_TOML), str(out)],
        cwd=ROOT,
        check=True,
    )
    return out
