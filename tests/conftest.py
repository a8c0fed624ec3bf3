"""Shared helpers: the repository's missions, small hand-built missions written to tmp_path, and one local
Ray instance for the tests that need it."""

from __future__ import annotations

import copy
import os
import shutil
import tempfile
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
MISSIONS = REPO / "missions"


def one_agent_mission(**entity_overrides) -> dict:
    """One simple aircraft flying straight east at 100 m; no interactions. A base for engine tests."""
    entity = {
        "team": "blue",
        "count": 1,
        "heading_deg": 0,
        "speed": 25,
        "spawn": {"x": [0, 0], "y": [0, 0], "z": [100, 100]},
        "motion": {"plugin": "simple_aircraft"},
        "autonomy": {"plugin": "straight"},
    }
    entity.update(entity_overrides)
    return {
        "name": "test",
        "run": {"dt": 0.1, "duration": 10, "seed": 3, "end_conditions": ["time_limit"]},
        "teams": [
            {"name": "blue", "base": [-5000, 0, 0]},
            {"name": "red", "base": [5000, 0, 0]},
        ],
        "entities": [entity],
        "interactions": [],
    }


@pytest.fixture
def write_mission(tmp_path):
    """Writes a mission dict as YAML and returns its path."""
    counter = iter(range(1000))

    def write(tree: dict, name: str | None = None) -> Path:
        path = tmp_path / (name or f"mission_{next(counter)}.yaml")
        path.write_text(yaml.safe_dump(copy.deepcopy(tree), sort_keys=False))
        return path

    return write


def loopback_only_network() -> bool:
    """Moves this process into a network namespace of its own, holding only the loopback interface (up).
    Ray listens on every interface whatever its node address (checked with Ray 2.61: the GCS server and the
    raylet on *, an agent on the Ethernet address), and nothing in it authenticates by default; in the
    namespace no other machine can reach it. False where the namespace cannot be made (not Linux, or
    without the capability): then the cluster runs on the host's network, on its loopback node address."""
    import ctypes
    import fcntl
    import socket
    import struct
    import sys

    if not sys.platform.startswith("linux"):
        return False
    clone_newnet, siocgifflags, siocsifflags, iff_up = 0x40000000, 0x8913, 0x8914, 0x1
    if ctypes.CDLL(None, use_errno=True).unshare(clone_newnet) != 0:
        return False
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:  # a new namespace's loopback starts down
        flags = struct.unpack("16sh", fcntl.ioctl(s, siocgifflags, struct.pack("16sh", b"lo", 0)))[1]
        fcntl.ioctl(s, siocsifflags, struct.pack("16sh", b"lo", flags | iff_up))
    return True


@pytest.fixture(scope="session")
def ray_cluster():
    """One local Ray instance for the whole session (starting one costs seconds), on two CPUs, in a network
    namespace of loopback only (loopback_only_network) where this machine allows one. Actors import test
    runners (tests.train.crashing_runner) by name, so they get the repository on their path; the
    instance's processes inherit this environment."""
    ray = pytest.importorskip("ray")
    if not loopback_only_network():
        import warnings

        warnings.warn("no network namespace for the test Ray cluster: it listens on this machine's interfaces")
    path = os.pathsep.join(p for p in (str(REPO), os.environ.get("PYTHONPATH")) if p)
    # A new instance of its own (address "local", its own session folder): with no address, ray.init joins
    # a cluster already running on this machine, whose end would then end this test session too.
    temp_dir = tempfile.mkdtemp(prefix="ray-", dir="/tmp")  # short: Ray's socket paths must fit 107 bytes
    ray.init(address="local", num_cpus=2, _node_ip_address="127.0.0.1", include_dashboard=False,
             logging_level="ERROR", object_store_memory=100 * 2**20, _temp_dir=temp_dir,
             runtime_env={"env_vars": {"PYTHONPATH": path}})
    yield ray
    ray.shutdown()
    shutil.rmtree(temp_dir, ignore_errors=True)
