"""The benchmark: named scenes (`scenes`) timed on REF and HAL and compared (`runner`).

Run it as ``python -m pyd3d9 bench``; see `pyd3d9.cli.bench` for the options.
"""

from .runner import SceneReport, format_table, run_scene, table_row
from .scenes import SCENES

__all__ = ["SCENES", "SceneReport", "format_table", "run_scene", "table_row"]
