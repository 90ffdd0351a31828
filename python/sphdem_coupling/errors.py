"""Error types of the Python participant, mirroring coupler/participant/Protocol.hpp."""


class CouplingError(RuntimeError):
    """A coupling failure: a peer's invalid message, a refused handshake, a lifecycle misuse."""


class PeerError(CouplingError):
    """A peer that did not answer within the deadline (dead or hung), or told us to stop."""


class CaseError(ValueError):
    """A case file problem (syntax, unknown or mistyped key); the message names file and key."""
