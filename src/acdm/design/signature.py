"""The kinematic signature (moved to :mod:`acdm.reconfig.signature`; re-exported)."""

from acdm.reconfig.signature import FULL_TURN, Mechanism, canonical_q, mechanism_signature

__all__ = ["FULL_TURN", "Mechanism", "canonical_q", "mechanism_signature"]
