"""CMAC function approximator (thesis 3.3.2, Albus's addressing with hashed memory).

``C`` partitioning layers of rectangular receptive fields, one width per input, each layer
offset from the base layer; an input activates one field per layer. The output is the sum of
the ``C`` addressed weights (eq 3.42); training moves every addressed weight by the same
``alpha (y_d - y) / C`` (eq 3.43).

Layer offsets and hashing follow Sutton's tiles3: inputs are scaled to field widths, layer
``t`` displaces input ``i`` by ``t (2 i + 1) / C`` of a width (asymmetric offsets, so that the
layers do not all shift along the diagonal), and the field's integer coordinates with the layer
number are hashed into a table of fixed size. The table remembers the full 64-bit hash of the
field that claimed each slot, so a slot shared by two fields counts as a collision
(``collisions``), as tiles3's index hash table counts its overfull inserts.

Everything is vectorised over a batch of inputs: ``indices`` of an ``(n, d)`` array is ``(n, C)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

_FNV_PRIME = np.uint64(0x100000001B3)
_FNV_OFFSET = np.uint64(0xCBF29CE484222325)
_EMPTY = np.uint64(0)


@dataclass(frozen=True)
class CmacConfig:
    """Shape of a CMAC: receptive-field width per input (input units), layers, table size."""

    widths: tuple[float, ...]
    layers: int = 128  # C (table 5.2)
    table_size: int = 1 << 18
    alpha: float = 0.1  # training rate of eq 3.43
    initial_output: float = 0.0  # the output of an input no update has reached

    def __post_init__(self) -> None:
        if not self.widths or any(not (w > 0.0 and np.isfinite(w)) for w in self.widths):
            raise ValueError(f"CMAC widths {self.widths}: each must be a positive finite number")
        if self.layers < 1 or self.table_size < self.layers:
            raise ValueError(f"CMAC layers {self.layers}, table {self.table_size}: need 1 <= layers <= table size")
        if not 0.0 < self.alpha <= 1.0:
            raise ValueError(f"CMAC alpha {self.alpha}: must be in (0, 1]")


class Cmac:
    """Weights of one CMAC and the addressing scheme of the module docstring."""

    def __init__(self, config: CmacConfig) -> None:
        self.config = config
        c, d = config.layers, len(config.widths)
        self._inv_width = 1.0 / np.asarray(config.widths, dtype=np.float64)
        layer = np.arange(c, dtype=np.int64)[:, None]
        self._offsets = layer * (2 * np.arange(d, dtype=np.int64)[None, :] + 1)  # (C, d), tiles3's
        self._layer_ids = np.arange(c, dtype=np.uint64)
        self.weights = np.full(config.table_size, config.initial_output / c, dtype=np.float64)
        self._owner = np.zeros(config.table_size, dtype=np.uint64)  # 0: slot unclaimed
        self.collisions = 0

    @property
    def owner(self) -> NDArray[np.uint64]:
        """The 64-bit hash of the field that claimed each slot (0: none)."""
        return self._owner

    @property
    def dims(self) -> int:
        return len(self.config.widths)

    def _hashes(self, x: NDArray[np.float64]) -> NDArray[np.uint64]:
        """(n, C) 64-bit hashes of the fields the inputs ``x`` (n, d) activate."""
        c = self.config.layers
        q = np.floor(x * self._inv_width * c).astype(np.int64)  # (n, d) in 1/C of a width
        coords = np.floor_divide(q[:, None, :] + self._offsets[None, :, :], c)  # (n, C, d)
        with np.errstate(over="ignore"):
            h = np.broadcast_to((_FNV_OFFSET ^ self._layer_ids) * _FNV_PRIME, coords.shape[:2]).copy()
            for i in range(coords.shape[2]):
                h = (h ^ coords[:, :, i].astype(np.uint64)) * _FNV_PRIME
            # splitmix64's finaliser: FNV alone leaves neighbouring fields in neighbouring slots.
            h = (h ^ (h >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
            h = (h ^ (h >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
            h ^= h >> np.uint64(31)
        h[h == _EMPTY] = np.uint64(1)  # 0 marks an unclaimed slot
        return h

    def _as_batch(self, x: ArrayLike) -> NDArray[np.float64]:
        a = np.asarray(x, dtype=np.float64)
        a = a.reshape(1, -1) if a.ndim == 1 else a
        if a.ndim != 2 or a.shape[1] != self.dims:
            raise ValueError(f"CMAC input of shape {np.shape(x)}: expected (..., {self.dims})")
        if not np.all(np.isfinite(a)):
            raise ValueError("CMAC input is not finite")
        return a

    def indices(self, x: ArrayLike) -> NDArray[np.int64]:
        """(n, C) table slots the inputs address (read only: claims nothing)."""
        return (self._hashes(self._as_batch(x)) % np.uint64(self.config.table_size)).astype(np.int64)

    def predict(self, x: ArrayLike) -> NDArray[np.float64]:
        """Eq 3.42 for each input: the sum of its C addressed weights, shape (n,)."""
        return self.weights[self.indices(x)].sum(axis=1)

    def trained_fraction(self, x: ArrayLike) -> NDArray[np.float64]:
        """For each input, the share of its C fields some update has reached (0: the output is
        still ``initial_output``; 1: every field was trained), shape (n,)."""
        hashes = self._hashes(self._as_batch(x))
        slots = (hashes % np.uint64(self.config.table_size)).astype(np.int64)
        return (self._owner[slots] == hashes).mean(axis=1)

    def update(self, x: ArrayLike, target: ArrayLike) -> NDArray[np.float64]:
        """Eq 3.43 for each input in turn (a batch is a sequence of single updates); returns the
        outputs before the update. Two layers of one input hashed to the same slot (a
        collision) both update it, as in tiles3; the output then moves by more than alpha."""
        a = self._as_batch(x)
        targets = np.broadcast_to(np.asarray(target, dtype=np.float64), (a.shape[0],))
        if not np.all(np.isfinite(targets)):
            raise ValueError("CMAC target is not finite")
        hashes = self._hashes(a)
        slots = (hashes % np.uint64(self.config.table_size)).astype(np.int64)
        before = np.empty(a.shape[0])
        step = self.config.alpha / self.config.layers
        for k in range(a.shape[0]):
            self._claim(slots[k], hashes[k])
            y = float(self.weights[slots[k]].sum())
            before[k] = y
            np.add.at(self.weights, slots[k], step * (targets[k] - y))
        return before

    def _claim(self, slots: NDArray[np.int64], hashes: NDArray[np.uint64]) -> None:
        owner = self._owner[slots]
        free = owner == _EMPTY
        self._owner[slots[free]] = hashes[free]
        self.collisions += int(np.count_nonzero(~free & (owner != hashes)))

    def load_state_dict(self, state: dict[str, object]) -> None:
        weights = np.asarray(state["weights"], dtype=np.float64)
        owner = np.asarray(state["owner"], dtype=np.uint64)
        if weights.shape != self.weights.shape or owner.shape != self._owner.shape:
            raise ValueError(f"CMAC state of {weights.shape[0]} weights: this CMAC has {self.weights.shape[0]}")
        self.weights, self._owner = weights.copy(), owner.copy()
        self.collisions = int(state.get("collisions", 0))  # type: ignore[call-overload]
