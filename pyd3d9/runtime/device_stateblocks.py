"""State-block calls of IDirect3DDevice9: CreateStateBlock, BeginStateBlock, EndStateBlock.

While recording, every Set* goes only into the recording (spec §1, Wine); the exception is
SetRenderTarget's reset of viewport and scissor, which reaches the device (spec §12.19).
Nesting BeginStateBlock, or EndStateBlock without Begin, is INVALIDCALL; Reset ends a
recording (the values recorded so far are dropped).

Depends on (other mixins of IDirect3DDevice9): `_recording` (device_states, which creates
it); `_read` / `_set` (state_routing, through stateblock9); `_hold`, `_unhold`,
`_const_limit` (device_bindings, through stateblock9); `_state`, `_caps` (through
stateblock9's `state_keys`).
"""

from __future__ import annotations

from ..com import ComMeta
from ..errors import D3D_OK, InvalidCallError
from .device_states import dword_arg
from .stateblock9 import IDirect3DStateBlock9, StateRecording, state_keys

__all__ = ["DeviceStateBlocksMixin"]


class DeviceStateBlocksMixin(metaclass=ComMeta):
    """State blocks of IDirect3DDevice9."""

    def CreateStateBlock(self, Type):
        """Create a state block holding the current values of a set of states.

        HRESULT CreateStateBlock(D3DSTATEBLOCKTYPE Type, IDirect3DStateBlock9** ppSB);

        Python: the out-parameter ppSB is the return value (refcount 1).

        A block holding the current values of the D3DSBT_ALL (1), PIXELSTATE (2) or
        VERTEXSTATE (3) states (see stateblock9 for the sets).
        """
        sbt = dword_arg("CreateStateBlock", "Type", Type)
        if sbt not in (1, 2, 3):
            raise InvalidCallError(f"CreateStateBlock: Type {sbt} is not D3DSBT_ALL (1), "
                                   f"D3DSBT_PIXELSTATE (2) or D3DSBT_VERTEXSTATE (3)")
        if self._recording is not None:
            raise InvalidCallError("CreateStateBlock: not allowed while a state block is being "
                                   "recorded (call EndStateBlock first)")
        recording = StateRecording(self)
        recording.capture(state_keys(self, sbt))
        return IDirect3DStateBlock9(self, recording, sbt)

    def BeginStateBlock(self):
        """Start recording state changes into a new state block.

        HRESULT BeginStateBlock();

        Python: returns D3D_OK.
        """
        if self._recording is not None:
            raise InvalidCallError("BeginStateBlock: a state block is already being recorded "
                                   "(state blocks do not nest)")
        self._recording = StateRecording(self)
        return D3D_OK

    def EndStateBlock(self):
        """Stop recording and return the recorded state block.

        HRESULT EndStateBlock(IDirect3DStateBlock9** ppSB);

        Python: the out-parameter ppSB is the return value.

        The recorded block (refcount 1).
        """
        if self._recording is None:
            raise InvalidCallError("EndStateBlock: BeginStateBlock was not called")
        recording, self._recording = self._recording, None
        return IDirect3DStateBlock9(self, recording)

    def _end_recording(self) -> None:
        if self._recording is not None:
            recording, self._recording = self._recording, None
            recording.drop()
