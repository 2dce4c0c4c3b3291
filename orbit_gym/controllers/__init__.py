"""Classical station-keeping controllers: the baselines a learned policy must beat.

They act on the observation alone (the agent's information: drag is unknown
to them too) and follow Stable-Baselines3's policy interface,
`predict(obs, state=None, episode_start=None, deterministic=True) -> (action, state)`,
so one evaluation path serves every policy and
`stable_baselines3.common.evaluation.evaluate_policy` accepts them. Batched
observations (n, k) give batched actions (n, 3). The laws with memory (a
filter, a plan) carry it in SB3's `state`.

- `laws`: `NoOp`, `Deadband`, `Feedback`, `KalmanFeedback`, `SlotDeadband`;
- `mpc`: `MPC` (band tasks) and `SlotMPC` (SlotKeep-v0), model-predictive control;
- `estimation`: the Kalman filter and the pulse modulator they share;
- `phasing`: `PhasePD` and `PhaseLPMPC`, the flock's differential-drag phasing laws (PhaseDrag-v0).
"""

from __future__ import annotations

from orbit_gym.controllers.laws import Controller, Deadband, Feedback, KalmanFeedback, NoOp, SlotDeadband
from orbit_gym.controllers.mpc import MPC, SlotMPC
from orbit_gym.controllers.phasing import PhaseLPMPC, PhasePD

CONTROLLERS: dict[str, type[Controller]] = {
    "noop": NoOp,
    "deadband": Deadband,
    "feedback": Feedback,
    "kalman_feedback": KalmanFeedback,
    "mpc": MPC,
    "slot_deadband": SlotDeadband,
    "slot_mpc": SlotMPC,
    "phase_pd": PhasePD,
    "phase_lp_mpc": PhaseLPMPC,
}
"""Command-line names of the classical controllers."""

__all__ = [
    "CONTROLLERS",
    "MPC",
    "Controller",
    "Deadband",
    "Feedback",
    "KalmanFeedback",
    "NoOp",
    "PhaseLPMPC",
    "PhasePD",
    "SlotDeadband",
    "SlotMPC",
]
