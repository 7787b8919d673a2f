"""The exception classes (crates/armduet-py/src/errors.rs): every armduet error derives from Error.
Part of the stubs of armduet._core: see __init__.pyi."""

class Error(Exception):
    """Base class of every armduet error."""

class InvalidInputError(Error):
    """An argument is NaN/infinite or has the wrong shape."""

class JointLimitError(Error):
    """A joint value is outside its allowed range."""

class UnreachableError(Error):
    """A pose lies outside the arm's workspace."""

class NoSolutionError(Error):
    """A reachable pose has no solution with the requested flags or ranges."""

class SingularError(Error):
    """A map is singular where it was evaluated."""

class ParameterError(Error):
    """Model or limit parameters are invalid."""

class PathError(Error):
    """A path leaves the workspace or a joint range, crosses a singularity, or needs a branch change."""

class InfeasibleError(Error):
    """No trajectory meets the bounds (a planner's answer, not a crash)."""

class ConflictError(Error):
    """No collision-free construction or plan exists under the given constraints."""

class ModelError(ParameterError):
    """A robot description cannot be used; the message names the element."""

class InternalError(Error):
    """A bug in armduet (a Rust panic caught at the binding boundary)."""
