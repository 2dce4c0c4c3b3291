"""Multi-agent (PettingZoo) views of the flock tasks: one agent per satellite over the same kernel.

Needs PettingZoo (`pip install orbit_gym[multiagent]`): `orbit_gym.multiagent.phase_drag_v0.parallel_env()`.
"""
