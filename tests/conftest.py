"""Test set-up: find the shared Panda model beside the checkout (as the Makefile does), and skip the
arm's tests with the reason when it is not there; hypothesis's examples.

Property tests draw the same examples on every run by default (profile "repeatable": derandomized,
so a run is a pure function of the code, as the project's "same seed, same numbers" asks of itself);
`HYPOTHESIS_PROFILE=explore` draws new examples each run to look for new failures, which then go
in as `@example`s.

numba's on-disk cache goes to `.numba-cache/<digest of every compiled module's source>`: numba keys a
cached function by its own file only, so a kernel that calls one from another module (the limit-surface
kernels call thesis_kernel's) would otherwise run stale code after that other module changes. Parallel
workers (pytest-xdist) share the folder safely: numba writes each entry to a temporary file and renames
it, and a missing or half-seen entry is compiled again.
"""

import hashlib
import os
from pathlib import Path

import pytest
from hypothesis import settings

settings.register_profile("repeatable", derandomize=True, print_blob=True, deadline=None)
settings.register_profile("explore", derandomize=False, print_blob=True, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "repeatable"))

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"


def _numba_cache_dir() -> Path:
    compiled = sorted(p for p in (ROOT / "src" / "pushlab").rglob("*.py") if "njit" in p.read_text())
    digest = hashlib.sha256(b"".join(p.read_bytes() for p in compiled)).hexdigest()[:16]
    return ROOT / ".numba-cache" / digest


os.environ.setdefault("NUMBA_CACHE_DIR", str(_numba_cache_dir()))  # before anything imports numba

if "MENAGERIE_ROOT" not in os.environ and (SHARED / "menagerie" / "franka_emika_panda").is_dir():
    os.environ["MENAGERIE_ROOT"] = str(SHARED / "menagerie")


def _panda_missing_reason() -> str | None:
    root = os.environ.get("MENAGERIE_ROOT")
    if root and (Path(root) / "franka_emika_panda" / "panda.xml").is_file():
        return None
    return (f"the Franka Panda model is not at MENAGERIE_ROOT={root!r} "
            f"(expected ../shared/menagerie/franka_emika_panda beside the checkout)")


def pytest_collection_modifyitems(config, items):
    reason = _panda_missing_reason()
    if reason is None:
        return
    for item in items:
        if item.path.name.startswith("test_panda"):
            item.add_marker(pytest.mark.skip(reason=reason))
