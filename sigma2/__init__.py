"""sigma2: a bit-exact SDS Sigma 2 (docs/isa.md), its 1975 assembler and tools."""
from sigma2.errors import MachineFault, Sigma2Error, SourceError, SourceErrors
from sigma2.machine import Machine, StopReason

__all__ = ["Machine", "StopReason", "MachineFault", "SourceError", "SourceErrors", "Sigma2Error"]
