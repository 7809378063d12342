"""Run YADE until a condition holds, without Python polling between short O.run() calls.

`O.run(n, True)` returns only ~10 ms after the engines stop (it polls), so calling it in a Python
loop of short chunks costs more than the physics of a small scene. Instead a PyRunner checks the
condition every `check_every` steps and pauses the simulation.
"""


def run_until(condition, max_steps, check_every=50):
    """Step until condition() is true (checked every `check_every` steps) or max_steps pass.
    Returns True when the condition fired."""
    import __main__
    from yade import O, PyRunner
    fired = [False]

    def check():
        if condition():
            fired[0] = True
            O.pause()

    __main__._demcal_run_until = check
    runner = PyRunner(command="_demcal_run_until()", iterPeriod=int(check_every), label="demcalRunUntil")
    O.engines = O.engines + [runner]
    try:
        O.run(int(max_steps), True)
    finally:
        O.engines = [e for e in O.engines if getattr(e, "label", "") != "demcalRunUntil"]
    return fired[0]
