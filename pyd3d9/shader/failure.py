"""ShaderError: how invalid bytecode is reported (D3DERR_INVALIDCALL, offset and rule)."""

from __future__ import annotations

from ..errors import InvalidCallError

__all__ = ["ShaderError"]


class ShaderError(InvalidCallError):
    """Invalid shader bytecode: D3DERR_INVALIDCALL with the token offset and the rule.

    ``offset`` is the DWORD index of the offending token (0 is the version token) and
    ``rule`` the sentence naming the broken rule; the message holds both.
    """

    def __init__(self, where: str, offset: int, token: int | None, rule: str) -> None:
        at = f"token {offset}" + (f" (0x{token:08X})" if token is not None else "")
        super().__init__(f"{where}: {at}: {rule}")
        self.offset = offset
        self.rule = rule
