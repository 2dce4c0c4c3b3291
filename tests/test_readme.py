"""The README's set-up commands are the ones CI runs, and its quick start runs."""

import contextlib
import io
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_ci_runs_the_readme_commands() -> None:
    setup = re.search(r"## Set up\n.*?```bash\n(.*?)```", README, re.S)
    assert setup is not None
    commands = [line.split("#")[0].strip() for line in setup.group(1).splitlines() if line.strip()]
    ci = (ROOT / ".ci" / "run").read_text()
    assert len(commands) == 2
    for command in commands:
        assert command in ci.splitlines(), command


def test_quick_start_runs() -> None:
    quick_start = README.split("## Quick start\n", 1)[1].split("\n## ", 1)[0]
    env_block, physics_block = re.findall(r"```python\n(.*?)```", quick_start, re.S)
    namespace: dict[str, object] = {}
    exec(compile(env_block, "README.md", "exec"), namespace)
    assert namespace["info"]["in_band"]  # type: ignore[index]
    namespace = {}
    exec(compile(physics_block, "README.md", "exec"), namespace)
    decay = namespace["model"].energy_sma(namespace["state"]) - namespace["model"].energy_sma(namespace["day"])  # type: ignore[attr-defined]
    assert 300.0 < decay < 500.0  # the README says ~390 m
    assert namespace["raised"].shape == (1000, 6)  # type: ignore[attr-defined]


def test_vector_quick_start_runs() -> None:
    section = README.split("## Many satellites at once\n", 1)[1].split("\n## ", 1)[0]
    vector_block, sb3_block = re.findall(r"```python\n(.*?)```", section, re.S)
    namespace: dict[str, object] = {}
    exec(compile(vector_block, "README.md", "exec"), namespace)
    assert namespace["obs"].shape == (1024, 10)  # type: ignore[attr-defined]
    # The SB3 block trains for 100k steps; run it with a small budget.
    short = sb3_block.replace("learn(100_000)", "learn(512)")
    assert short != sb3_block
    exec(compile(short, "README.md", "exec"), {})


def test_physics_reentry_block_runs() -> None:
    section = README.split("## Physics\n", 1)[1].split("\n## ", 1)[0]
    block = re.findall(r"```python\n(.*?)```", section, re.S)[0]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {})
    hours = re.fullmatch(r"re-entered after (\d+\.\d) h\n", out.getvalue())
    assert hours is not None and f"# {hours.group(1)} h" in block  # the comment says what it prints


def test_space_environment_block_runs() -> None:
    section = README.split("### The space environment\n", 1)[1].split("\n## ", 1)[0].split("\n### ", 1)[0]
    (block,) = re.findall(r"```python\n(.*?)```", section, re.S)
    out = io.StringIO()
    namespace: dict[str, object] = {}
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), namespace)
    assert out.getvalue().startswith("{'f107': 223.4, 'f107a': 176.2, 'ap': 105.0, 'ap_3h'")
    assert 330e3 < float(namespace["h"]) < 370e3  # type: ignore[arg-type]
    assert 0.0 <= float(namespace["sunlit"]) <= 1.0  # type: ignore[arg-type]


def test_files_the_readme_shows_are_in_the_repository() -> None:
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README)
    assert images
    for path in images:
        assert (ROOT / path).is_file(), path
    assert (ROOT / "agents" / "pretrained" / "benchmark" / "results.md").is_file()  # its tables: test_pretrained


def test_atmosphere_block_runs() -> None:
    section = README.split("### The atmosphere: NRLMSIS 2.1 at table cost\n", 1)[1].split("\n## ", 1)[0]
    (block,) = re.findall(r"```python\n(.*?)```", section, re.S)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {})
    printed = out.getvalue()
    for value in ("5.99e-12", "1.36e-11", "5.95e-13", ": 917 m", ": 59 m"):
        assert value in printed, value  # the comments say what it prints
    assert "5.99e-12, then 1.36e-11" in block and "# 5.95e-13" in block and "# 917, 59" in block


@pytest.mark.parametrize("heading", ["## The realistic tasks", "### Storms as they happen: the -v1 tasks"])
def test_realistic_tasks_blocks_run_and_print_what_they_say(heading: str) -> None:
    section = README.split(heading, 1)[1].split("\n### ", 1)[0].split("\n## ", 1)[0]
    (block,) = re.findall(r"```python\n(.*?)```", section, re.S)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {})
    said = [line.split("# ", 1)[1].strip() for line in block.splitlines() if line.startswith("print(")]
    assert out.getvalue().splitlines() == said


def test_wrappers_block_runs() -> None:
    section = README.split("### Learning entrants: memory, the onboard filter, residual control\n", 1)[1]
    block = re.findall(r"```python\n(.*?)```", section.split("\n### ", 1)[0], re.S)[0]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(block, "README.md", "exec"), {})
    assert f"# {out.getvalue().strip()}" in block  # the comment says what it prints
