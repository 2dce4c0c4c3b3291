"""The README's set-up commands are the ones CI runs; its code blocks and the docs pages' run and print what
their comments say; the README links only to files that exist."""

import contextlib
import io
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def section(page: str, heading: str, own: bool = False) -> str:
    """The text under `heading` in `page` (a path from the repository root), to the next heading of its level
    or above (with `own`, to any next heading); headings inside code fences do not count."""
    lines = (ROOT / page).read_text().splitlines()
    starts = [k for k, line in enumerate(lines) if re.fullmatch(r"#+ " + re.escape(heading), line)]
    assert len(starts) == 1, f"{page} has {len(starts)} headings {heading!r}"
    level = len(lines[starts[0]].split(" ", 1)[0])
    body, fence = [], False
    for line in lines[starts[0] + 1 :]:
        fence ^= line.startswith("```")
        m = re.match(r"^(#+) ", line)
        if m and not fence and (own or len(m.group(1)) <= level):
            break
        body.append(line)
    return "\n".join(body)


def blocks(text: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", text, re.S)


def run(block: str, name: str) -> tuple[str, dict[str, object]]:
    out, namespace = io.StringIO(), {}  # type: ignore[var-annotated]
    with contextlib.redirect_stdout(out):
        exec(compile(block, name, "exec"), namespace)
    return out.getvalue(), namespace


def test_ci_runs_the_readme_commands() -> None:
    setup = re.search(r"```bash\n(.*?)```", section("README.md", "Set up"), re.S)
    assert setup is not None
    commands = [line.split("#")[0].strip() for line in setup.group(1).splitlines() if line.strip()]
    ci = (ROOT / ".ci" / "run").read_text()
    assert len(commands) == 2
    for command in commands:
        assert command in ci.splitlines(), command


def test_the_readme_fits_on_a_page() -> None:
    assert len(README.splitlines()) <= 300


def test_quick_start_runs() -> None:
    env_block, physics_block = blocks(section("README.md", "Quick start"))
    _, namespace = run(env_block, "README.md")
    assert namespace["info"]["in_band"]  # type: ignore[index]
    _, namespace = run(physics_block, "README.md")
    decay = namespace["model"].energy_sma(namespace["state"]) - namespace["model"].energy_sma(namespace["day"])  # type: ignore[attr-defined]
    assert 300.0 < decay < 500.0  # the README says ~390 m
    assert namespace["raised"].shape == (1000, 6)  # type: ignore[attr-defined]


def test_vector_quick_start_runs() -> None:
    vector_block, sb3_block = blocks(section("docs/performance.md", "Many satellites at once"))
    _, namespace = run(vector_block, "performance.md")
    assert namespace["obs"].shape == (1024, 10)  # type: ignore[attr-defined]
    # The SB3 block trains for 100k steps; run it with a small budget.
    short = sb3_block.replace("learn(100_000)", "learn(512)")
    assert short != sb3_block
    run(short, "performance.md")


def test_physics_reentry_block_runs() -> None:
    block = blocks(section("docs/physics.md", "The propagator", own=True))[0]
    printed, _ = run(block, "physics.md")
    hours = re.fullmatch(r"re-entered after (\d+\.\d) h\n", printed)
    assert hours is not None and f"# {hours.group(1)} h" in block  # the comment says what it prints


def test_space_environment_block_runs() -> None:
    (block,) = blocks(section("docs/physics.md", "The space environment", own=True))
    printed, namespace = run(block, "physics.md")
    assert printed.startswith("{'f107': 223.4, 'f107a': 176.2, 'ap': 105.0, 'ap_3h'")
    assert 330e3 < float(namespace["h"]) < 370e3  # type: ignore[arg-type]
    assert 0.0 <= float(namespace["sunlit"]) <= 1.0  # type: ignore[arg-type]


def test_atmosphere_block_runs() -> None:
    (block,) = blocks(section("docs/physics.md", "The atmosphere: NRLMSIS 2.1 at table cost"))
    printed, _ = run(block, "physics.md")
    for value in ("5.99e-12", "1.36e-11", "5.95e-13", ": 917 m", ": 59 m"):
        assert value in printed, value  # the comments say what it prints
    assert "5.99e-12, then 1.36e-11" in block and "# 5.95e-13" in block and "# 917, 59" in block


@pytest.mark.parametrize(
    ("page", "heading"),
    [
        ("docs/tasks/realistic.md", "The realistic tasks: OrbitKeepRealistic and SlotKeep"),
        ("docs/tasks/storms.md", "Storms as they happen: the -v1 tasks"),
        ("docs/tasks/phase_drag.md", "A flock phased by differential drag: PhaseDrag-v0"),
    ],
)
def test_realistic_tasks_blocks_run_and_print_what_they_say(page: str, heading: str) -> None:
    (block,) = blocks(section(page, heading, own=True))
    printed, _ = run(block, page)
    said = [line.split("# ", 1)[1].strip() for line in block.splitlines() if line.startswith("print(")]
    assert printed.splitlines() == said


def test_the_flocks_shared_policy_block_runs() -> None:
    pytest.importorskip("pettingzoo")
    (block,) = blocks(section("docs/tasks/phase_drag.md", "Learning"))
    printed, _ = run(block, "phase_drag.md")
    assert f"# {printed.strip()}" in block  # the comment says what it prints


def test_wrappers_block_runs() -> None:
    block = blocks(section("docs/agents.md", "Learning entrants: memory, the onboard filter, residual control"))[0]
    printed, _ = run(block, "agents.md")
    assert f"# {printed.strip()}" in block  # the comment says what it prints


def test_files_the_readme_links_are_in_the_repository() -> None:
    links = re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", README)
    assert links
    for path in links:
        if not path.startswith("http"):
            assert (ROOT / path).exists(), path
    assert (ROOT / "agents" / "pretrained" / "benchmark" / "results.md").is_file()  # its tables: test_pretrained
