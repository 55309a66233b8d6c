"""ID3DXEffectStateManager: the interface an application implements to receive an effect's
state changes instead of the device (ID3DXEffect.SetStateManager).

Each callback has the name and the arguments of the device method the effect would call
otherwise (SetRenderState(State, Value), SetTexture(Stage, pTexture), SetLight(Index,
pLight), SetVertexShaderConstantF(RegisterIndex, pConstantData, RegisterCount), ...), so a
manager can forward to a device, filter redundant calls, or log them.  Values arrive as the
device would get them: DWORDs for render, stage and sampler states (a float state's IEEE
bits), D3DLIGHT9 / D3DMATERIAL9 copies, a 4x4 float32 array for a transform, lists for
shader constants.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

__all__ = ["ID3DXEffectStateManager"]


class ID3DXEffectStateManager(ABC):
    """Base for a state manager: subclass it and implement every callback."""

    @abstractmethod
    def SetTransform(self, State, pMatrix):
        """Receive the effect's SetTransform call (as the device method of that name).

        HRESULT SetTransform(D3DTRANSFORMSTATETYPE State, CONST D3DMATRIX* pMatrix);"""

    @abstractmethod
    def SetMaterial(self, pMaterial):
        """Receive the effect's SetMaterial call (as the device method of that name).

        HRESULT SetMaterial(CONST D3DMATERIAL9* pMaterial);"""

    @abstractmethod
    def SetLight(self, Index, pLight):
        """Receive the effect's SetLight call (as the device method of that name).

        HRESULT SetLight(DWORD Index, CONST D3DLIGHT9* pLight);"""

    @abstractmethod
    def LightEnable(self, Index, Enable):
        """Receive the effect's LightEnable call (as the device method of that name).

        HRESULT LightEnable(DWORD Index, BOOL Enable);"""

    @abstractmethod
    def SetRenderState(self, State, Value):
        """Receive the effect's SetRenderState call (as the device method of that name).

        HRESULT SetRenderState(D3DRENDERSTATETYPE State, DWORD Value);"""

    @abstractmethod
    def SetTexture(self, Stage, pTexture):
        """Receive the effect's SetTexture call (as the device method of that name).

        HRESULT SetTexture(DWORD Stage, LPDIRECT3DBASETEXTURE9 pTexture);"""

    @abstractmethod
    def SetTextureStageState(self, Stage, Type, Value):
        """Receive the effect's SetTextureStageState call (as the device method of that name).

        HRESULT SetTextureStageState(DWORD Stage, D3DTEXTURESTAGESTATETYPE Type,
        DWORD Value);"""

    @abstractmethod
    def SetSamplerState(self, Sampler, Type, Value):
        """Receive the effect's SetSamplerState call (as the device method of that name).

        HRESULT SetSamplerState(DWORD Sampler, D3DSAMPLERSTATETYPE Type, DWORD Value);"""

    @abstractmethod
    def SetNPatchMode(self, NumSegments):
        """Receive the effect's SetNPatchMode call (as the device method of that name).

        HRESULT SetNPatchMode(FLOAT NumSegments);"""

    @abstractmethod
    def SetFVF(self, FVF):
        """Receive the effect's SetFVF call (as the device method of that name).

        HRESULT SetFVF(DWORD FVF);"""

    @abstractmethod
    def SetVertexShader(self, pShader):
        """Receive the effect's SetVertexShader call (as the device method of that name).

        HRESULT SetVertexShader(LPDIRECT3DVERTEXSHADER9 pShader);"""

    @abstractmethod
    def SetVertexShaderConstantF(self, RegisterIndex, pConstantData, RegisterCount):
        """Receive the effect's SetVertexShaderConstantF call (as the device method of that name).

        HRESULT SetVertexShaderConstantF(UINT RegisterIndex, CONST FLOAT* pConstantData,
        UINT RegisterCount);"""

    @abstractmethod
    def SetVertexShaderConstantI(self, RegisterIndex, pConstantData, RegisterCount):
        """Receive the effect's SetVertexShaderConstantI call (as the device method of that name).

        HRESULT SetVertexShaderConstantI(UINT RegisterIndex, CONST INT* pConstantData,
        UINT RegisterCount);"""

    @abstractmethod
    def SetVertexShaderConstantB(self, RegisterIndex, pConstantData, RegisterCount):
        """Receive the effect's SetVertexShaderConstantB call (as the device method of that name).

        HRESULT SetVertexShaderConstantB(UINT RegisterIndex, CONST BOOL* pConstantData,
        UINT RegisterCount);"""

    @abstractmethod
    def SetPixelShader(self, pShader):
        """Receive the effect's SetPixelShader call (as the device method of that name).

        HRESULT SetPixelShader(LPDIRECT3DPIXELSHADER9 pShader);"""

    @abstractmethod
    def SetPixelShaderConstantF(self, RegisterIndex, pConstantData, RegisterCount):
        """Receive the effect's SetPixelShaderConstantF call (as the device method of that name).

        HRESULT SetPixelShaderConstantF(UINT RegisterIndex, CONST FLOAT* pConstantData,
        UINT RegisterCount);"""

    @abstractmethod
    def SetPixelShaderConstantI(self, RegisterIndex, pConstantData, RegisterCount):
        """Receive the effect's SetPixelShaderConstantI call (as the device method of that name).

        HRESULT SetPixelShaderConstantI(UINT RegisterIndex, CONST INT* pConstantData,
        UINT RegisterCount);"""

    @abstractmethod
    def SetPixelShaderConstantB(self, RegisterIndex, pConstantData, RegisterCount):
        """Receive the effect's SetPixelShaderConstantB call (as the device method of that name).

        HRESULT SetPixelShaderConstantB(UINT RegisterIndex, CONST BOOL* pConstantData,
        UINT RegisterCount);"""
