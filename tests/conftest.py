import numpy as np
import pytest

from mobicoop.scenario import default_system


@pytest.fixture(scope="session")
def system():
    """The shipped two-PUMA system."""
    return default_system()


@pytest.fixture
def rng():
    return np.random.default_rng(1234)
