"""hexmpc from Python: the C++ core of the `hexmpc` command, without a second implementation.

    import hexmpc
    r = hexmpc.run("configs/recommended/case1.json")
    r.status, r.summary["metrics"], r.trace["z"]     # numpy views of the trace, no copy
    hexmpc.trace_frame(r)                           # a pandas DataFrame (needs pandas)

Functions: run, validate, equilibrium, sweep. Step-wise: Controller (your simulator flies it),
Plant (the CLI's CVODE plant) and Detector (the scenario's failure detector alone). Errors: InputError (.file, .path, .message), NumericalError,
IntegratorError, OutputError, NoSolutionError, all subclasses of hexmpc.Error; each has the
`exit_code` of the CLI for the same failure.
"""
from ._hexmpc import (  # noqa: F401
    __version__,
    Controller,
    Detector,
    Error,
    InputError,
    IntegratorError,
    NoSolutionError,
    NumericalError,
    OutputError,
    Plant,
    RunResult,
    SweepResult,
    equilibrium,
    run,
    sweep,
    validate,
)


def trace_frame(result):
    """The trace of a RunResult as a pandas DataFrame, one column per trace column (needs pandas)."""
    import pandas

    return pandas.DataFrame(result.trace_array, columns=result.columns, copy=False)


RunResult.trace_frame = trace_frame

__all__ = [
    "Controller", "Detector", "Error", "InputError", "IntegratorError", "NoSolutionError", "NumericalError", "OutputError",
    "Plant", "RunResult", "SweepResult", "equilibrium", "run", "sweep", "trace_frame", "validate",
]
