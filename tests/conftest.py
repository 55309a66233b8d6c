"""Loads the REF-vs-HAL harness as a pytest plugin (fixtures devtype, d3d9_device, d3d9_compare),
and pytester for the tests of the plugin itself.

Installed copies register the harness through the ``pytest11`` entry point named
``pyd3d9.testing``; pytest then skips it here because a plugin of that name is registered.
"""

pytest_plugins = ["pyd3d9.testing", "pytester"]
