"""The build is reproducible: packaging again gives the same bytes (both versions' FMUs with every
platform's binary, and the SSP), the icons
drawn again included."""

import subprocess

from conftest import ROOT

NAMES = [
    "RehabController.fmu",
    "Leg2Dof.fmu",
    "fmi3/RehabController.fmu",
    "fmi3/Leg2Dof.fmu",
    "RehabSystem.ssp",
]


def build(out):
    subprocess.run(
        ["cargo", "run", "--release", "--quiet", "-p", "fmu-build", "--", "--no-cosim",
         "--out", str(out)],
        cwd=ROOT,
        check=True,
        capture_output=True,
    )
    return {n: (out / n).read_bytes() for n in NAMES}


def test_two_builds_give_the_same_bytes(tmp_path):
    first, second = build(tmp_path / "a"), build(tmp_path / "b")
    for n in NAMES:
        assert first[n] == second[n], n
