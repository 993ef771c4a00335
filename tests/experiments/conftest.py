"""Shared fixtures: small campaigns in the fast ModelWorld (the thesis model as the hidden truth)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # for `helpers`, shared with the test modules
from helpers import FAST, run_cli  # noqa: E402


@pytest.fixture(scope="session")
def small_store(tmp_path_factory):
    """Every method and cost on two materials, one trial per cell, plus a second push-distance set."""
    path = tmp_path_factory.mktemp("store") / "small.sqlite"
    rc = run_cli("campaign", "--out", str(path), "--trials", "1", "--workers", "1", "--materials", "paper,acrylic",
                 "--push-distances", "0.04,0.02+0.08", *FAST)
    assert rc == 0
    return path
