"""pyd3d9: Direct3D 9 rebuilt in Python (the analogue of d3d9.dll)."""
