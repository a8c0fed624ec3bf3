"""Fixtures of the env tests."""

import pytest


@pytest.fixture
def torch_one_thread():
    """torch on one thread and seeded, for the RL clients' tests (put back after): results that do not
    depend on the machine's core count, and no oversubscription beside the other tests."""
    torch = pytest.importorskip("torch")
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    yield
    torch.set_num_threads(threads)
