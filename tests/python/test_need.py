"""scripts/lib.sh's `need`, the one install helper of the scripts: what is missing is
installed from Debian, and what is still missing fails naming it; nothing is skipped.
apt-get is a stub here (it records its arguments and installs nothing), so the test needs
neither root nor the network."""

import os
import re
import subprocess
from pathlib import Path

from conftest import ROOT


def need(tmp_path, *specs):
    """Runs `need SPECS` with a stub apt-get first on PATH; returns (status, stderr,
    the stub's calls)."""
    stub = tmp_path / "bin"
    stub.mkdir(exist_ok=True)
    calls = tmp_path / "apt-calls"
    (stub / "apt-get").write_text(f'#!/bin/sh\necho "$*" >> {calls}\n')
    (stub / "apt-get").chmod(0o755)
    env = {**os.environ, "PATH": f"{stub}:{os.environ['PATH']}"}
    done = subprocess.run(["bash", "-c", 'source scripts/lib.sh; need "$@"', "need", *specs],
                          cwd=ROOT, env=env, capture_output=True, text=True)
    return done.returncode, done.stderr, calls.read_text().splitlines() if calls.exists() else []


def test_what_is_there_installs_nothing(tmp_path):
    # A command on PATH, a file, and an installed package.
    status, err, calls = need(tmp_path, "bash:bash", "coreutils:/bin/ls", "coreutils")
    assert (status, calls) == (0, []), err


def test_what_cannot_be_had_is_installed_then_fails_by_name(tmp_path):
    status, err, calls = need(tmp_path, "bash:bash", "crane-absent:/nonexistent/tool",
                              "crane-absent-too:no-such-command-here")
    assert status == 1
    assert calls[0] == "update -qq"
    assert calls[1].split()[-2:] == ["crane-absent", "crane-absent-too"], calls
    assert "/nonexistent/tool (Debian package crane-absent) is missing" in err, err


def test_no_other_script_installs_or_skips_on_its_own():
    # The helper is the one place that calls apt-get; no script prints SKIPPED.
    for script in sorted((ROOT / "scripts").glob("*.sh")):
        text = script.read_text()
        if script.name != "lib.sh":
            assert "apt-get" not in text, script.name
        assert not re.search(r"\bSKIPPED\b", text), script.name
    assert "apt-get" not in (ROOT / "master/c-host/build.sh").read_text()
