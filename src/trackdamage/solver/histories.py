"""What the integrator returns: time histories, named, for the post-processing layer."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Histories:
    """Decimated state and wheel outputs, and the outputs recorded at every step, with their names.

    ``t`` (n_out,) s and ``q`` (n_out, ndof) m or rad; ``w`` (n_out, nw, len(outputs)) the variant's wheel outputs;
    ``t_full`` (n_steps,) s and ``full`` (n_steps, nw, len(record)) the outputs recorded at every step."""

    t: np.ndarray
    q: np.ndarray
    w: np.ndarray
    outputs: tuple[str, ...]
    t_full: np.ndarray
    full: np.ndarray
    record: tuple[str, ...]

    def output(self, name: str) -> np.ndarray:
        """Decimated wheel output ``name``, (n_out, nw)."""
        return self.w[:, :, self.outputs.index(name)]

    def recorded(self, name: str) -> np.ndarray:
        """Per-step wheel output ``name``, (n_steps, nw)."""
        return self.full[:, :, self.record.index(name)]


__all__ = ["Histories"]
