"""The errors of sandglass: every one a subclass of :class:`Error`."""

import re

__all__ = ["Error", "InputError", "RunError"]


class Error(Exception):
    """Base of every error sandglass raises on purpose."""


class InputError(Error):
    """Bad input: a case or study file, a ``set=`` override, an argument.

    The message is the command line's ``FILE:LINE: key 'KEY': REASON``; the parts are
    attributes: ``file``, ``line`` (0 for a ``set=`` override), ``key`` and ``reason``.
    """

    def __init__(self, message, file="", line=0, key="", reason=""):
        super().__init__(message)
        self.file, self.line, self.key, self.reason = file, line, key, reason


_STEP = re.compile(r"at step (\d+), t = ([-+0-9.eE]+) s")
_PARTICLES = re.compile(r"\bparticles? (\d+)(?: and (\d+))?")


class RunError(Error):
    """A guard stopped the run (a non-finite state, an overlap beyond its bound, a particle out
    of the domain, a runaway speed) or a run could not go on (a foreign checkpoint, say).

    The message is the engine's diagnosis; ``step``, ``time`` (s) and ``particle_ids`` (case-file
    ids, a list) are read from it when it names them (else None, None and []).
    """

    def __init__(self, message):
        super().__init__(message)
        m = _STEP.search(message)
        self.step = int(m.group(1)) if m else None
        self.time = float(m.group(2)) if m else None
        p = _PARTICLES.search(message)
        self.particle_ids = [int(g) for g in p.groups() if g is not None] if p else []
