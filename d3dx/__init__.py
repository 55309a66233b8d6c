"""d3dx: the analogue of d3dx9.dll, built on pyd3d9."""
