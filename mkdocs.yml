site_name: orbit_gym
site_description: Gymnasium environments for low-Earth-orbit station keeping, the propagator under them, classical controllers, RL baselines and their benchmark.
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  hooks.py
repo_name: orbit_gym
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
  palette:
    scheme: default
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.superfences
hooks:
  - docs/hooks.py
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: null
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tasks:
      - Overview, the shared environment, customising: tasks/index.md
      - The realistic tasks: tasks/realistic.md
      - OrbitKeep-v0: tasks/OrbitKeep-v0.md
      - OrbitKeepRealistic-v0: tasks/OrbitKeepRealistic-v0.md
      - SlotKeep-v0: tasks/SlotKeep-v0.md
      - OrbitKeepRealistic-v1: tasks/OrbitKeepRealistic-v1.md
      - SlotKeep-v1: tasks/SlotKeep-v1.md
      - Storms as they happen: tasks/storms.md
      - 'A flock: PhaseDrag-v0': tasks/phase_drag.md
  - Physics: physics.md
  - Agents and the benchmark: agents.md
  - Ray RLlib: rllib.md
  - Performance: performance.md
  - Development: development.md
  - Examples:
      - examples/index.md
      - The conics: examples/conics.md
      - Invariants of free motion: examples/invariants.md
      - Reference frames: examples/frames.md
      - Elements and state vectors: examples/coe_round_trip.md
      - Orbit types and J2 drift: examples/orbit_types.md
      - Perturbations ranked: examples/perturbations.md
      - Drag decay and lifetime: examples/drag_lifetime.md
      - Station keeping by each controller: examples/station_keeping.md
  - API reference:
      - orbit_gym.physics: api/physics.md
      - orbit_gym.envs: api/envs.md
      - orbit_gym.controllers: api/controllers.md
      - orbit_gym.wrappers: api/wrappers.md
      - orbit_gym.multiagent: api/multiagent.md
      - Bridges (SB3, RLlib): api/bridges.md
