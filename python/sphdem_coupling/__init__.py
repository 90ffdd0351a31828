"""Python participant of the SPH–DEM coupling protocol (proto/README.md): a fluid or a solid
written in Python takes part in a coupled run with the C++ coupler, with the same lifecycle and
checks as coupler/participant/Participant.hpp."""
from .case import (CouplingSettings, case_hash, coupling_settings, hash_text, load_case,
                   participant_options, resolve_endpoint)
from .errors import CaseError, CouplingError, PeerError
from .interface import InterfaceForces, InterfaceState
from .participant import Participant, Timing

__version__ = "0.1.0"  # the project's one version (CMakeLists.txt; tests check they agree)

__all__ = ["Participant", "Timing", "InterfaceState", "InterfaceForces", "CouplingError",
           "PeerError", "CaseError", "case_hash", "hash_text", "load_case", "coupling_settings",
           "participant_options", "resolve_endpoint", "CouplingSettings"]
