"""rotary_pendulum (being split into one file per concern)."""
from .model import SPEC

__all__ = ["SPEC"]
