"""Samples of a running scene, taken by a PyRunner every `every` steps."""


class Recorder:
    """A PyRunner that appends a row (from the current `probe`) every `every` steps.

    One recorder may serve several scenes: call `engine()` for each new engine list; `rows`
    carries over (set `rows = []` to start a new table)."""

    def __init__(self, every):
        self.every = int(every)
        self.rows = []
        self.probe = None

    def engine(self):
        import __main__
        from yade import PyRunner
        # PyRunner runs a command string in __main__: bind this recorder there
        __main__._demcal_record = self.record
        return PyRunner(command="_demcal_record()", iterPeriod=self.every, label="demcalRecorder")

    def record(self):
        if self.probe is not None:
            self.rows.append(self.probe())
