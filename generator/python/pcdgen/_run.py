"""What simulate() returns: a dict of NumPy arrays and "summary" (docs/python.md), with plot().

The extension module's simulate() and System.simulate() are wrapped once, when compile() imports
the module, so that a run knows the system's names; the C++ binding and the runtime are unchanged.
plot() draws with matplotlib's object API (a Figure, no pyplot): no window, no global figure, so
it works in a script, a notebook or a headless test alike.
"""

import functools

from . import _clearance


class Run(dict):
    """The recorded columns of one closed-loop run and its "summary", as a dict; plot() draws them."""

    def __init__(self, columns, system=None, coordinate_names=(), input_names=()):
        super().__init__(columns)
        self.system = system
        self.coordinate_names = list(coordinate_names)
        self.input_names = list(input_names)

    def plot(self, figsize=(8.0, 9.0)):
        """A matplotlib Figure of the run: ϕs and κs (log scale), q, and the applied inputs with the
        commanded ones dashed, against t. Needs matplotlib (Debian: python3-matplotlib)."""
        try:
            from matplotlib.figure import Figure
        except ImportError as e:
            raise ImportError("Run.plot() needs matplotlib (Debian: python3-matplotlib): %s" % e) from None
        t = self["t"]
        figure = Figure(figsize=figsize, layout="constrained")
        energy, configuration, inputs = figure.subplots(3, 1, sharex=True)
        energy.semilogy(t, self["phi_s"], label="ϕs")
        energy.semilogy(t, self["kappa_s"], label="κs")
        energy.set_ylabel("ϕs, κs")
        energy.legend(loc="upper right")
        for i in range(self["q"].shape[1]):
            configuration.plot(t, self["q"][:, i], label=self._name(self.coordinate_names, i, "q"))
        configuration.set_ylabel("q")
        configuration.legend(loc="upper right", ncol=2)
        for i in range(self["u"].shape[1]):
            line, = inputs.plot(t, self["u"][:, i], label=self._name(self.input_names, i, "u"))
            inputs.plot(t, self["u_cmd"][:, i], linestyle="--", color=line.get_color(), linewidth=0.8)
        inputs.set_ylabel("u (dashed: commanded)")
        inputs.set_xlabel("t [s]")
        inputs.legend(loc="upper right", ncol=2)
        summary = self.get("summary") or {}
        title = "%s, %s" % (self.system or "run", summary.get("controller", "?"))
        if summary.get("t_stop") is not None:
            title += ", t_stop = %.3g s" % summary["t_stop"]
        figure.suptitle(title)
        return figure

    @staticmethod
    def _name(names, i, prefix):
        return names[i] if i < len(names) else "%s%d" % (prefix, i + 1)


def attach(module):
    """Makes `module` (a compiled system) return Run from simulate() and System().simulate()."""
    names = dict(system=module.name, coordinate_names=module.coordinate_names, input_names=module.input_names)
    method = module.System.simulate

    @functools.wraps(method)
    def system_simulate(self, clearance=True, **options):
        # clearance=False skips the clearance to control.obstacles (one pcdgen process per run).
        if not isinstance(clearance, bool):
            raise ValueError("'clearance' takes True or False, got %r" % (clearance,))
        run = method(self, **options)
        return Run(_clearance.add(module, run) if clearance else run, **names)

    module.System.simulate = system_simulate

    @functools.wraps(module.simulate)
    def simulate(**options):
        return module.System().simulate(**options)

    module.simulate = simulate
