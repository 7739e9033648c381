"""Shared fixtures: the shipped Cybership II designs, synthesised once per session."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs"
CS2_CONTROLLERS = [SPECS / "controllers" / f"cs2-{n}.yaml" for n in ("pid", "afb-low", "afb-high")]


@pytest.fixture(scope="session")
def cs2_results():
    from dpdesign.pipeline.synth import synthesize_file

    return {p.stem: synthesize_file(p) for p in CS2_CONTROLLERS}


@pytest.fixture(scope="session")
def cs2_gainfiles(tmp_path_factory, cs2_results):
    from dpdesign.files.gainfile import write_gain_file

    d = tmp_path_factory.mktemp("gains")
    paths = {}
    for name, res in cs2_results.items():
        paths[name] = write_gain_file(d / f"{name}.gains.yaml", res.document)
    return paths
