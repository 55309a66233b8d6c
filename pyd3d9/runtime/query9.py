"""IDirect3DQuery9: EVENT, OCCLUSION and the timestamp queries.

The devices are synchronous: a draw has finished when its call returns, or, when HAL
deferred it, at the latest when a query is issued or polled (both run the deferred draws
first; an occlusion query counts draws that are never deferred). So a query's result is
ready as soon as it is ended, and `GetData` never has to wait:
- before any Issue the query is *signaled* with its initial value: `(S_OK, value)` (EVENT
  TRUE, OCCLUSION 0 samples, TIMESTAMP 0, TIMESTAMPDISJOINT FALSE, TIMESTAMPFREQ 1 GHz);
- between Issue(BEGIN) and Issue(END) the result does not exist yet: `(S_FALSE, None)`;
- after Issue(END): `(S_OK, value)`.
`GetData(dwSize, dwGetDataFlags)` returns `(hr, value)` (DESIGN §3: the out-parameter pData
becomes a return value; S_FALSE is a status, not an error). dwSize 0 polls: the value is
None. Otherwise dwSize must be at least `GetDataSize()`.

Issue rules: EVENT, TIMESTAMP and TIMESTAMPFREQ take only D3DISSUE_END; OCCLUSION and
TIMESTAMPDISJOINT take BEGIN and END (an END without BEGIN counts nothing; a second BEGIN
restarts). Occlusion results count the samples that passed depth/stencil in every draw
between BEGIN and END (the backend's return value).
"""

from __future__ import annotations

import time

from ..com import DeviceChild
from ..errors import D3D_OK, S_FALSE, InvalidCallError
from ..structs import as_index

__all__ = ["IDirect3DQuery9", "QUERY_DATA_SIZES", "BRACKETED_QUERIES"]

#: D3DQUERYTYPE → GetDataSize for the supported types.
QUERY_DATA_SIZES = {8: 4, 9: 4, 10: 8, 11: 4, 12: 8}
#: Types that take D3DISSUE_BEGIN.
BRACKETED_QUERIES = frozenset((9, 11))
_INITIAL = {8: 1, 9: 0, 10: 0, 11: 0, 12: 1_000_000_000}
_ISSUE_END, _ISSUE_BEGIN = 1, 2


class IDirect3DQuery9(DeviceChild):
    """An asynchronous query (results are always ready once ended; see the module docstring)."""

    _interfaces = ("IDirect3DQuery9",)

    def __init__(self, device, query_type: int):
        super().__init__(device)
        self._type = query_type
        self._building = False
        self._value = _INITIAL[query_type]
        self._samples = 0

    def GetDevice(self):
        """Get the device of the query.

        HRESULT GetDevice(IDirect3DDevice9** ppDevice);

        Python: the out-parameter ppDevice is the return value (AddRef'd).
        """
        self._device.AddRef()
        return self._device

    def GetType(self):
        """Get the query type.

        D3DQUERYTYPE GetType();

        Python: as in C.
        """
        return self._type

    def GetDataSize(self):
        """Get the size in bytes of the query's result.

        DWORD GetDataSize();

        Python: as in C.
        """
        return QUERY_DATA_SIZES[self._type]

    def Issue(self, dwIssueFlags):
        """Mark the beginning or end of the commands the query measures.

        HRESULT Issue(DWORD dwIssueFlags);

        Python: returns D3D_OK.
        """
        where = "IDirect3DQuery9.Issue"
        if as_index(dwIssueFlags) not in (_ISSUE_END, _ISSUE_BEGIN):
            raise InvalidCallError(f"{where}: dwIssueFlags {dwIssueFlags!r} must be D3DISSUE_BEGIN "
                                   f"(2) or D3DISSUE_END (1)")
        self._device._flush_draws()       # what the query brackets are the draws before it
        if dwIssueFlags == _ISSUE_BEGIN:
            if self._type not in BRACKETED_QUERIES:
                raise InvalidCallError(f"{where}: this query type ({self._type}) takes only "
                                       f"D3DISSUE_END")
            self._building = True
            self._samples = 0
            if self._type == 9 and self not in self._device._active_queries:
                self._device._active_queries.append(self)
            return D3D_OK
        if self._type == 9:
            if self in self._device._active_queries:
                self._device._active_queries.remove(self)
            self._value = self._samples if self._building else 0
        elif self._type == 10:
            self._value = time.perf_counter_ns()
        elif self._type == 11:
            self._value = 0
        self._building = False
        return D3D_OK

    def GetData(self, dwSize=None, dwGetDataFlags=0):
        """Poll the query's result.

        HRESULT GetData(void* pData, DWORD dwSize, DWORD dwGetDataFlags);

        Python: pData is dropped and the status is returned with the value: a tuple (S_OK, value)
        or (S_FALSE, None); S_FALSE is returned, not raised.

        `(S_OK, value)` when the result exists, `(S_FALSE, None)` between BEGIN and END.
        `dwSize` None means GetDataSize(); 0 polls without returning the value.
        """
        where = "IDirect3DQuery9.GetData"
        size = self.GetDataSize() if dwSize is None else dwSize
        if not isinstance(size, int) or (size != 0 and size < self.GetDataSize()):
            raise InvalidCallError(f"{where}: dwSize {dwSize!r} must be 0 (poll) or at least "
                                   f"GetDataSize() ({self.GetDataSize()})")
        if as_index(dwGetDataFlags) not in (0, 1):
            raise InvalidCallError(f"{where}: dwGetDataFlags {dwGetDataFlags!r} must be 0 or "
                                   f"D3DGETDATA_FLUSH")
        self._device._flush_draws()
        if self._building:
            return S_FALSE, None
        return D3D_OK, (self._value if size else None)

    def _count_samples(self, samples: int) -> None:
        """Called by the device after each draw while this occlusion query is building."""
        self._samples += int(samples)

    def _free(self) -> None:
        if self in self._device._active_queries:
            self._device._active_queries.remove(self)
        super()._free()

    def _describe_leak(self) -> str:
        return f"IDirect3DQuery9 type {self._type} (refcount {self._refcount})"
