"""What run_study() returns: a dict ("summary", "runs", "files") with plot(), the success rate of
each controller against the error, one panel per system, drawn with matplotlib's object API (a
Figure, no pyplot), like Run.plot(). The gnuplot PNG the command line writes shows the same data."""

# Where two controllers have the same success rate, each line stays visible: its own marker and
# dash, drawn thinner than the one before it.
_STYLES = [("o", "-"), ("s", "--"), ("^", "-."), ("D", ":"), ("v", (0, (5, 1, 1, 1))), ("x", (0, (1, 2)))]


def _rate(cell):
    rate = cell["statistics"]["success_rate"]
    return float("nan") if rate is None else rate  # no runs in the cell: a gap, not zero


class Study(dict):
    """The study's summary and runs, as a dict; plot() draws the success rates."""

    def plot(self, figsize=None):
        """A matplotlib Figure: per system, the fraction of successful runs of each controller against
        the error option's value (cells a system refuses are left out). Needs python3-matplotlib."""
        try:
            from matplotlib.figure import Figure
        except ImportError as e:
            raise ImportError("Study.plot() needs matplotlib (Debian: python3-matplotlib): %s" % e) from None
        settings = self["summary"]["settings"]
        cells = self["summary"]["cells"]
        systems, controllers = settings["systems"], settings["controllers"]
        figure = Figure(figsize=figsize or (4.0 * len(systems) + 2.0, 3.6), layout="constrained")
        axes = figure.subplots(1, len(systems), sharey=True, squeeze=False)[0]
        for ax, system in zip(axes, systems):
            for k, controller in enumerate(controllers):
                mine = [c for c in cells if c["system"] == system and c["controller"] == controller
                        and "not_applicable" not in c]
                if not mine:
                    continue
                marker, dash = _STYLES[k % len(_STYLES)]
                ax.plot([c["inertia_error"] for c in mine], [_rate(c) for c in mine],
                        marker=marker, linestyle=dash, linewidth=2.6 - 0.4 * (k % 5), markersize=7 - k % 4,
                        label=controller)
            ax.set_title(system)
            ax.set_xlabel(settings["error_option"])
            ax.set_ylim(-0.05, 1.05)
        axes[0].set_ylabel("success rate")
        if axes[0].get_lines():
            axes[0].legend(loc="best")  # matplotlib 3.6 (Debian 12) has no legend outside the axes
        return figure
