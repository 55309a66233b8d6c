"""Loads the REF-vs-HAL harness as a pytest plugin (fixtures devtype, d3d9_device, d3d9_compare),
and pytester for the tests of the plugin itself.

Installed copies register the harness through the ``pytest11`` entry point named
``pyd3d9.testing``; pytest then skips it here because a plugin of that name is registered.
"""

pytest_plugins = ["pyd3d9.testing", "pytester"]

import os

from hypothesis import settings

# CI runs the same hypothesis examples every time (a landing must not depend on luck);
# local runs keep exploring new ones and remember failures in .hypothesis/.
settings.register_profile("ci", derandomize=True, database=None, deadline=None)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")
