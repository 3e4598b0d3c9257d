"""The examples run as a new user runs them: the Python quick start and the C++ example are the same
loop and print the same figures; the arm keeps its safety distance from the ball."""

import os
import re
import subprocess
import sys

import pytest


def numbers(text):
    """The numbers in a line of text."""
    return [float(x) for x in re.findall(r"[-+]?\d+\.?\d*(?:e[-+]?\d+)?", text)]


def test_the_quickstart_and_the_cpp_example_are_the_same_loop(project, shared):
    py = subprocess.run([sys.executable, str(project / "examples/python/quickstart.py")], capture_output=True,
                        text=True, timeout=300, env={**os.environ, "IRK_SHARED_DIR": str(shared)})
    assert py.returncode == 0, py.stderr
    lines = py.stdout.splitlines()
    assert lines[0].startswith("tracking error") and lines[1].startswith("closest approach")
    clearance, safety = numbers(lines[1])[:2]
    assert clearance >= safety
    cpp_program = os.environ.get("IRK_FOLLOW_CIRCLE")
    if not cpp_program:
        pytest.skip("IRK_FOLLOW_CIRCLE is not set (ctest sets it)")
    cpp = subprocess.run([cpp_program, str(shared), str(project)], capture_output=True, text=True, timeout=300)
    assert cpp.returncode == 0, cpp.stderr
    cpp_lines = cpp.stdout.splitlines()
    assert lines[:2] == cpp_lines[:2]
    rungs_py = dict(re.findall(r"'(\w+)': (\d+)", lines[2]))
    rungs_cpp = dict(re.findall(r"(\w+) (\d+)", cpp_lines[2].split(":", 1)[1]))
    assert {k.lower(): v for k, v in rungs_py.items()} == rungs_cpp


def test_the_plot_example(project, tmp_path):
    pytest.importorskip("matplotlib", reason="the plot example needs matplotlib (python3-matplotlib)")
    out = tmp_path / "run.png"
    p = subprocess.run([sys.executable, str(project / "examples/python/plot_run.py"),
                        str(project / "data/scenarios/paper_example1.yaml"), "-o", str(out), "--duration", "1"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    again = subprocess.run([sys.executable, str(project / "examples/python/plot_run.py"),
                            str(project / "data/scenarios/paper_example1.yaml"), "-o", str(out)],
                           capture_output=True, text=True, timeout=300)
    assert again.returncode != 0 and "nothing is replaced" in again.stderr
