"""A delay line: rows of numbers go in stamped with the step at which they fall due, and come
out in order once the clock reaches that step. Used for both the command and observation
paths.

The line is a ring of preallocated arrays (``due``, ``rows``, ``ring`` = [head, count]), so
that compiled code (the world's command switching, the fused training frame) can push and
pop without Python; :func:`push_row`, :func:`pop_due_row` and :func:`pop_due_rows` are those
operations.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def push_row(due: np.ndarray, rows: np.ndarray, ring: np.ndarray, at: int,
             values: np.ndarray) -> bool:
    """Append ``values`` falling due at step ``at``; False (and nothing written) when full."""
    head, count = ring[0], ring[1]
    capacity = due.shape[0]
    if count == capacity:
        return False
    slot = (head + count) % capacity
    due[slot] = at
    rows[slot, :] = values
    ring[1] = count + 1
    return True


@numba.njit(cache=True)
def pop_due_row(due: np.ndarray, ring: np.ndarray, step: int) -> int:
    """Remove the oldest row if it is due at or before ``step``; its slot in ``rows`` (read
    it before the next push), or -1 when none is due."""
    head, count = ring[0], ring[1]
    if count == 0 or due[head] > step:
        return -1
    ring[0] = (head + 1) % due.shape[0]
    ring[1] = count - 1
    return head


@numba.njit(cache=True)
def pop_due_rows(due: np.ndarray, rows: np.ndarray, ring: np.ndarray, step: int) -> np.ndarray:
    """Remove every row due at or before ``step``; a copy of them, oldest first."""
    head, count = ring[0], ring[1]
    capacity = due.shape[0]
    n = 0
    while n < count and due[(head + n) % capacity] <= step:
        n += 1
    out = np.empty((n, rows.shape[1]))
    for k in range(n):
        out[k] = rows[(head + k) % capacity]
    ring[0] = (head + n) % capacity
    ring[1] = count - n
    return out


class DelayLine:
    """FIFO of rows of ``width`` numbers, released a fixed number of physics steps after they
    enter. Pushing onto a full line doubles its capacity."""

    def __init__(self, delay_steps: int, width: int, capacity: int = 16) -> None:
        if delay_steps < 0:
            raise ValueError(f"delay must be non-negative, got {delay_steps} steps")
        self.delay_steps = delay_steps
        self.due = np.zeros(capacity, dtype=np.int64)
        self.rows = np.zeros((capacity, width))
        self.ring = np.zeros(2, dtype=np.int64)  # [head, count]

    def push(self, step: int, values: np.ndarray) -> None:
        """Enter ``values`` at clock ``step``; they fall due at ``step + delay_steps``."""
        if not push_row(self.due, self.rows, self.ring, step + self.delay_steps, values):
            self.grow()
            push_row(self.due, self.rows, self.ring, step + self.delay_steps, values)

    def grow(self) -> None:
        """Double the capacity, keeping the waiting rows in order (the arrays are replaced:
        compiled callers read them afresh)."""
        order = (self.ring[0] + np.arange(self.ring[1])) % len(self.due)
        capacity = 2 * len(self.due)
        due, rows = np.zeros(capacity, dtype=np.int64), np.zeros((capacity, self.rows.shape[1]))
        due[: len(order)], rows[: len(order)] = self.due[order], self.rows[order]
        self.due, self.rows = due, rows
        self.ring[0] = 0

    def next_due(self) -> int | None:
        """Step at which the oldest waiting row falls due, or None when empty."""
        return int(self.due[self.ring[0]]) if self.ring[1] else None

    def pop_due(self, step: int) -> np.ndarray:
        """Remove every row due at or before ``step``; returns them, oldest first, as a new
        (rows, width) array."""
        return pop_due_rows(self.due, self.rows, self.ring, step)

    def clear(self) -> None:
        self.ring[:] = 0

    def __len__(self) -> int:
        return int(self.ring[1])
