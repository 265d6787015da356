"""Make the literal transcription of Algorithm 1 (a test helper module) importable; the
``resource_warnings`` fixture."""

import gc
import sys
import warnings
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))


@pytest.fixture
def resource_warnings():
    """``f(action)``: the ResourceWarnings (unclosed pipes, unreaped processes) raised while
    ``action()`` runs and the garbage it left is collected."""

    def collect(action) -> list[str]:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            action()
            gc.collect()
        return [str(w.message) for w in caught if issubclass(w.category, ResourceWarning)]

    return collect
