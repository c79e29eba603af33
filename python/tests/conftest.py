"""Shared fixtures: the safevln CLI of this build and a tiny generated benchmark."""
import os
import subprocess

import pytest

BIN = os.environ.get("SAFEVLN_BIN", "build/bin/safevln")
SHARED = os.environ.get("SAFEVLN_SHARED_DATA", "../shared/data")
SOURCE = os.environ.get("SAFEVLN_SOURCE_DIR", ".")


def run_cli(*args, cwd=None):
    """Runs the safevln CLI; returns the completed process (stdout, stderr as text)."""
    return subprocess.run([BIN, *args], cwd=cwd, capture_output=True, text=True)


@pytest.fixture(scope="session")
def tiny_benchmark(tmp_path_factory):
    """A generated benchmark with only its `tiny` split (a few houses, a few seconds)."""
    root = tmp_path_factory.mktemp("bench") / "benchmark"
    p = run_cli("gen", "benchmark", "--tiny-only", "--out", str(root))
    assert p.returncode == 0, p.stderr
    return root


@pytest.fixture(scope="session")
def shared_data():
    if not os.path.isdir(SHARED):
        pytest.skip("shared test data not found at " + SHARED)
    return SHARED
