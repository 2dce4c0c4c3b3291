"""MkDocs hooks: the pages and figures the site builds from the code, so that every figure is made by code the
build runs.

- `examples/*.py` run (each asserts the numbers its page states; a failing
  assertion fails the build) and become one page each: the script's
  docstring, its figure, its table and its source.
- Each registered task gets a page: its class docstring (the task's
  documentation), an animated GIF of an episode drawn by the env's own
  renderer, and its section of the published benchmark.
- `<!-- readme: HEADING -->` in a page is replaced by that section of
  README.md (one source for the text both show), its headings moved down to
  fit and its images copied into the site.
- `<!-- benchmark -->` is replaced by the published benchmark's tables
  (`agents/pretrained/benchmark/results.md`) and its performance profiles;
  `<!-- benchmark: ENV_ID -->` by that task's section of them.
"""

from __future__ import annotations

import importlib.util
import inspect
import re
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
BENCHMARK = ROOT / "agents" / "pretrained" / "benchmark" / "results.md"
TASKS = {  # env id -> (its class, the controller that flies its GIF)
    "OrbitKeep-v0": ("orbit_gym.envs.orbit_keep:OrbitKeepEnv", "mpc"),
    "OrbitKeepRealistic-v0": ("orbit_gym.envs.realistic:OrbitKeepRealisticEnv", "mpc"),
    "SlotKeep-v0": ("orbit_gym.envs.slot_keep:SlotKeepEnv", "slot_mpc"),
    "OrbitKeepRealistic-v1": ("orbit_gym.envs.realistic:OrbitKeepRealisticV1Env", "mpc"),
    "SlotKeep-v1": ("orbit_gym.envs.slot_keep:SlotKeepV1Env", "slot_mpc"),
}
GIF_FRAMES = 48
_work = Path(tempfile.mkdtemp(prefix="orbit_gym_docs_"))


def _add(files: Files, config: Any, uri: str, path: Path | None = None, content: str | None = None) -> None:
    if path is not None:
        files.append(File.generated(config, uri, abs_src_path=str(path)))
    else:
        files.append(File.generated(config, uri, content=content or ""))


def _load(path: Path) -> Any:
    spec = importlib.util.spec_from_file_location(f"orbit_gym_example_{path.stem}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def example_page(path: Path, out: Path) -> tuple[str, str, float]:
    """Run example `path` into `out`; its title, its page (markdown) and the seconds it took."""
    module = _load(path)
    started = time.perf_counter()
    module.main(out)
    seconds = time.perf_counter() - started
    doc = inspect.getdoc(module) or path.stem
    head, _, body = doc.partition("\n\n")  # the docstring's first paragraph is the title
    title = " ".join(head.split())
    body = re.sub(r"\n\s*python examples/\S+\.py \[OUT_DIR\]\s*$", "", body.strip())
    parts = [f"# {title.rstrip('.')}\n", body, ""]
    figure = out / f"{path.stem}.png"
    if figure.is_file():
        parts.append(f"![{title}]({path.stem}.png)\n")
    table = out / f"{path.stem}.md"
    if table.is_file():
        parts += [table.read_text(), ""]
    parts.append(f"Run it: `python examples/{path.name} [OUT_DIR]` ({seconds:.1f} s in this build; it asserts every "
                 "number above, so the page cannot drift from the code).\n")  # fmt: skip
    parts += ['??? example "The script"', "", "    ```python"]
    parts += [f"    {line}" if line else "" for line in path.read_text().splitlines()]
    parts += ["    ```", ""]
    return title, "\n".join(parts), seconds


def task_gif(env_id: str, controller: str, path: Path) -> None:
    """An animated GIF of one episode of `env_id` flown by `controller` (seed 1000), drawn by the env's renderer."""
    import numpy as np
    from PIL import Image

    from orbit_gym.controllers import CONTROLLERS
    from orbit_gym.envs import env_class

    env = env_class(env_id)(render_mode="rgb_array")
    obs, _ = env.reset(seed=1000)
    law = CONTROLLERS[controller]()
    state, start = None, np.ones(1, dtype=bool)
    steps = env.unwrapped.config.episode_days * 86400 / env.unwrapped.config.decision_interval_s
    every = max(1, int(steps) // GIF_FRAMES)
    frames = []
    for t in range(int(steps)):
        action, state = law.predict(obs[None], state=state, episode_start=start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, _, terminated, truncated, _ = env.step(action[0])
        if t % every == every - 1 or terminated or truncated:
            frame = Image.fromarray(env.render())
            frames.append(frame.resize((frame.width * 3 // 4, frame.height * 3 // 4), Image.Resampling.LANCZOS))
        if terminated or truncated:
            break
    env.close()
    palette = [f.convert("P", palette=Image.Palette.ADAPTIVE, colors=96) for f in frames]
    palette[0].save(path, save_all=True, append_images=palette[1:], duration=120, loop=0, optimize=True)


def benchmark_section(env_id: str) -> str:
    """The task's section of the published benchmark (agents/pretrained/benchmark/results.md)."""
    text = BENCHMARK.read_text()
    match = re.search(rf"^#+ {re.escape(env_id)}\n(.*?)(?=^#+ |\Z)", text, flags=re.M | re.S)
    if match is None:
        return "(not in the published benchmark)"
    shift = re.search(rf"^#+ {re.escape(env_id)} under shift\n(.*?)(?=^#+ |\Z)", text, flags=re.M | re.S)
    return match.group(1).strip() + ("" if shift is None else "\n\n### Under shift\n\n" + shift.group(1).strip())


def task_page(env_id: str, target: str, controller: str) -> str:
    module, _, name = target.partition(":")
    cls = getattr(importlib.import_module(module), name)
    doc = inspect.getdoc(cls) or ""
    summary, _, sections = doc.partition("\n")
    return "\n".join(
        [
            f"# {env_id}\n",
            f'`gym.make("{env_id}")` · class `{module}.{name}` · vector env `gym.make_vec("{env_id}", num_envs=N)`\n',
            summary,
            "",
            f"![an episode of {env_id} flown by {controller}]({env_id}.gif)\n",
            f"*One episode (seed 1000, the benchmark's first held-out scenario) flown by `{controller}`, "
            f"drawn by the env's own `render()`; {GIF_FRAMES} frames of the 10 days.*\n",
            sections.strip(),
            "",
            "## Benchmark\n",
            "From `agents/benchmark.py` (the [Agents](../agents.md) page explains the method; the table is "
            "`agents/pretrained/benchmark/results.md`):\n",
            benchmark_section(env_id),
            "",
        ]
    )


def flock_gif(path: Path, days_per_frame: int = 5) -> None:
    """An animated GIF of PhaseDrag-v0 (12 satellites from 2014-03-01, seed 1000) flown by `phase_lp_mpc`: the
    env's own frames (render_mode "rgb_array"): the flock on its ring in the flock's frame (slots as ticks),
    and every satellite's slot error over time."""
    import gymnasium as gym
    import numpy as np
    from PIL import Image

    from orbit_gym.controllers import CONTROLLERS

    env = gym.make("PhaseDrag-v0", render_mode="rgb_array")
    law = CONTROLLERS["phase_lp_mpc"]()
    obs, _ = env.reset(seed=1000, options={"start_date": "2014-03-01"})
    frames, state, start, day = [Image.fromarray(env.render())], None, np.ones(1, dtype=bool), 0
    while True:
        action, state = law.predict(obs, state, start)
        start = np.zeros(1, dtype=bool)
        obs, _, terminated, truncated, _ = env.step(action)
        day += 1
        if terminated or truncated or day % days_per_frame == 0:
            frames.append(Image.fromarray(env.render()))
        if terminated or truncated:
            break
    palette = [f.convert("P", palette=Image.Palette.ADAPTIVE, colors=64) for f in frames]
    palette[0].save(path, save_all=True, append_images=palette[1:], duration=150, loop=0, optimize=True)


def on_files(files: Files, config: Any) -> Files:
    sys.path[:0] = [str(ROOT), str(EXAMPLES)]  # the examples import their shared _publish.py
    timings = []
    out = _work / "examples"
    for path in sorted(EXAMPLES.glob("[a-z]*.py")):
        title, page, seconds = example_page(path, out)
        timings.append((path.stem, title, seconds))
        _add(files, config, f"examples/{path.stem}.md", content=page)
        for made in out.glob(f"{path.stem}.png"):
            _add(files, config, f"examples/{made.name}", path=made)
    index = ["# Examples: the orbital-dynamics lecture, computed\n",
             "Each page is a short script in `examples/` that reproduces a piece of the lecture the physics "
             "comes from with `orbit_gym.physics`, draws a figure and asserts the numbers it states. The docs "
             "build runs every one of them.\n",
             "| example | what it shows | seconds in this build |", "|---|---|---|"]  # fmt: skip
    for stem, title, seconds in timings:
        index.append(f"| [{stem}]({stem}.md) | {title} | {seconds:.1f} |")
    _add(files, config, "examples/index.md", content="\n".join(index) + "\n")
    for env_id, (target, controller) in TASKS.items():
        gif = _work / f"{env_id}.gif"
        task_gif(env_id, controller, gif)
        _add(files, config, f"tasks/{env_id}.gif", path=gif)
        _add(files, config, f"tasks/{env_id}.md", content=task_page(env_id, target, controller))
    flock = _work / "phase_drag.gif"
    flock_gif(flock)
    _add(files, config, "tasks/phase_drag.gif", path=flock)
    for image in re.findall(r"!\[[^\]]*\]\(([^)]+\.png)\)", (ROOT / "README.md").read_text()):
        _add(files, config, f"readme/{image}", path=ROOT / image)
    for image in sorted(BENCHMARK.parent.glob("*.png")):
        _add(files, config, f"benchmark/{image.name}", path=image)
    return files


def benchmark_tables(up: str) -> str:
    """The published benchmark's tables, then each task's performance profile."""
    text = BENCHMARK.read_text().split("\n\n", 1)[1].strip()  # without the "Made by" line the page states
    profiles = [f"![performance profiles, {p.stem[: -len('_profile')]}]({up}benchmark/{p.name})"
                for p in sorted(BENCHMARK.parent.glob("*_profile.png"))]  # fmt: skip
    return text + "\n\n" + "\n".join(profiles)


def readme_section(heading: str, depth: int) -> str:
    """README.md's section under `heading` (up to the next heading of its level or above), its headings moved
    so the section's own heading sits at `depth`, images pointing at their copies under readme/."""
    lines = (ROOT / "README.md").read_text().splitlines()
    level, start = None, None
    for k, line in enumerate(lines):
        m = re.match(r"^(#+) (.*)$", line)
        if m and m.group(2).strip() == heading:
            level, start = len(m.group(1)), k
            break
    if start is None or level is None:
        raise ValueError(f"README.md has no heading {heading!r}")
    end = len(lines)
    fence = False
    for k in range(start + 1, len(lines)):
        fence ^= lines[k].startswith("```")
        m = re.match(r"^(#+) ", lines[k])
        if m and not fence and len(m.group(1)) <= level:
            end = k
            break
    shift = depth - level
    body, fence = [], False
    for line in lines[start:end]:
        if line.startswith("```"):
            fence = not fence
        m = re.match(r"^(#+) (.*)$", line)
        if m and not fence:
            line = "#" * max(1, len(m.group(1)) + shift) + " " + m.group(2)
        body.append(line)
    return "\n".join(body)


def on_page_markdown(markdown: str, page: Any, config: Any, files: Files) -> str:
    up = "../" * page.file.src_uri.count("/")

    def include(m: re.Match[str]) -> str:
        text = readme_section(m.group(2).strip(), int(m.group(1) or 2))
        text = re.sub(r"!\[([^\]]*)\]\(([^)]+\.png)\)", rf"![\1]({up}readme/\2)", text)
        return re.sub(r"\]\(docs/", f"]({up}", text)  # the README's links into docs/, from this page

    markdown = markdown.replace("<!-- benchmark -->", benchmark_tables(up))
    markdown = re.sub(r"<!-- benchmark: (\S+) -->", lambda m: benchmark_section(m.group(1)), markdown)
    return re.sub(r"<!-- readme(?::(\d))?: (.*?) -->", include, markdown)
