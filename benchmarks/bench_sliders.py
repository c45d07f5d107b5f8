"""One slider move of every chapter's interactive figure in a kernel, against the 50 ms bar.

A move is what the ipywidgets slider triggers: :meth:`KernelFigure.update` (the NumPy
model, the limits, the artists) plus the new image (blit onto the cached background and
PNG encoding, :meth:`KernelFigure.png`) and the assignment to the ``ipywidgets.Image``
that the front end then shows. Every parameter of every figure is dragged across its
range. Run: ``.venv/bin/python benchmarks/bench_sliders.py``. Prints medians and the
90th percentile of the wall time, and the median CPU time (user + sys of the process: on
a busy machine the wall time mostly measures the other jobs); asserts nothing.
"""

import statistics
import time

import numpy as np

from piezoavc import live
from piezoavc.live.kernel import KernelFigure

BAR_MS = 50.0


def main(moves_per_parameter=25):
    worst = worst_cpu = 0.0
    for chapter, factory in live.FIGURES.items():
        figure = factory()
        kernel = KernelFigure(figure)
        kernel.widget()  # the Image and HTML widgets exist: a move also sets their values
        parameters = list(figure.parameters) + ([figure.readout] if figure.readout else [])
        times, cpu = [], []
        for parameter in parameters:
            for value in np.linspace(parameter.low, parameter.high, moves_per_parameter):
                value = float(round(value)) if parameter.integer else float(value)
                start, start_cpu = time.perf_counter(), time.process_time()
                kernel.update(**{parameter.name: value})
                times.append(time.perf_counter() - start)
                cpu.append(time.process_time() - start_cpu)
            kernel.update(**{parameter.name: parameter.default})
        times.sort()
        median, p90 = statistics.median(times), times[int(0.9 * len(times)) - 1]
        worst = max(worst, median)
        worst_cpu = max(worst_cpu, statistics.median(cpu))
        verdict = "within" if p90 * 1e3 < BAR_MS else "OVER"
        print(
            f"ch. {chapter} {figure.key:11s} move (update + image): median {1e3 * median:5.1f} ms, "
            f"p90 {1e3 * p90:5.1f} ms, max {1e3 * times[-1]:5.1f} ms, CPU median {1e3 * statistics.median(cpu):4.1f} ms  "
            f"[{verdict} the {BAR_MS:g} ms bar]"
        )
    print(f"slowest median {1e3 * worst:.1f} ms (CPU {1e3 * worst_cpu:.1f} ms)")


if __name__ == "__main__":
    main()
