"""Matplotlib figures (PNG/SVG). Headless: the Agg backend is selected on import."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")


def save_figure(fig, path, dpi: int = 150) -> Path:
    """Write ``fig`` atomically to ``path`` (format from the suffix; rendered in memory, see
    :mod:`gearpump.results.io`) and close it."""
    import matplotlib.pyplot as plt

    from gearpump.results.io import write_atomic

    path = Path(path)
    try:
        write_atomic(path, lambda buffer: fig.savefig(buffer, dpi=dpi,
                                                      format=path.suffix.lstrip(".")))
    finally:
        plt.close(fig)
    return path
