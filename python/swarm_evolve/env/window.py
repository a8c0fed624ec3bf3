"""render_mode="human": the env's frames in a live window (matplotlib's, a dependency already), updated at
every reset and step as PettingZoo's MPE updates its own."""

from __future__ import annotations

import os
import sys

import numpy as np

NON_INTERACTIVE = ("agg", "cairo", "pdf", "pgf", "ps", "svg", "template")


def check_display() -> None:
    """Raises ValueError, one line, where no window can be opened (Linux without an X or Wayland display)."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise ValueError("render_mode='human' needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is set; use "
                         "render_mode='rgb_array' for frames as arrays (or run under xvfb-run)")


class Window:
    def __init__(self, title: str, fps: float):
        check_display()
        import matplotlib
        import matplotlib.pyplot as plt

        try:
            if matplotlib.get_backend().lower() in NON_INTERACTIVE or "inline" in matplotlib.get_backend().lower():
                plt.switch_backend("TkAgg")
            self._figure = plt.figure(title)
        except Exception as error:  # no toolkit, or the display refused the connection
            raise ValueError(f"render_mode='human' cannot open a window ({type(error).__name__}: "
                             f"{str(error).splitlines()[0] if str(error) else 'no detail'}); use "
                             f"render_mode='rgb_array'") from None
        self._plt = plt
        self._pause = 1.0 / fps
        self._image = None

    def show(self, frame: np.ndarray) -> None:
        if self._image is None:
            axes = self._figure.add_axes((0, 0, 1, 1))
            axes.set_axis_off()
            self._image = axes.imshow(frame)
            self._figure.set_size_inches(frame.shape[1] / 100, frame.shape[0] / 100)
            self._plt.show(block=False)
        else:
            self._image.set_data(frame)
        self._plt.pause(self._pause)  # draws and runs the window's event loop for one frame's time

    def close(self) -> None:
        self._plt.close(self._figure)
