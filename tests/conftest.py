"""Test-wide settings.

In CI (env CI set) hypothesis runs derandomized: the same examples on every run, so a
submission's CI result is reproducible and a failure can be replayed locally with
``CI=1 python -m pytest``. Elsewhere it explores new examples each run.
"""

import os

from hypothesis import settings

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")
