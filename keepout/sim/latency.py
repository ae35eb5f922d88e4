"""A delay line: items go in stamped with the step at which they fall due, and come out in
order once the clock reaches that step. Used for both the observation and command paths.
"""

from __future__ import annotations

from collections import deque
from typing import Generic, TypeVar

T = TypeVar("T")


class DelayLine(Generic[T]):
    """FIFO of items released a fixed number of physics steps after they enter."""

    def __init__(self, delay_steps: int) -> None:
        if delay_steps < 0:
            raise ValueError(f"delay must be non-negative, got {delay_steps} steps")
        self.delay_steps = delay_steps
        self._queue: deque[tuple[int, T]] = deque()

    def push(self, step: int, item: T) -> None:
        """Enter ``item`` at clock ``step``; it falls due at ``step + delay_steps``."""
        self._queue.append((step + self.delay_steps, item))

    def next_due(self) -> int | None:
        """Step at which the oldest waiting item falls due, or None when empty."""
        return self._queue[0][0] if self._queue else None

    def pop_due(self, step: int) -> list[T]:
        """Remove and return, oldest first, every item due at or before ``step``."""
        queue = self._queue
        due = []
        while queue and queue[0][0] <= step:
            due.append(queue.popleft()[1])
        return due

    def clear(self) -> None:
        self._queue.clear()

    def __len__(self) -> int:
        return len(self._queue)
