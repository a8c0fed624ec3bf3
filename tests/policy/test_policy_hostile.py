"""Policy files that looked valid but cost memory, or ended in a traceback (issue #33 §4, §6): each is
refused with one PolicyError line naming the file, before any large array is read."""

import io
import zipfile

import numpy as np
import pytest

from swarm_evolve import npz, policy
from swarm_evolve.policy import PolicyError
from swarm_evolve.sim import Simulator
from tests.policy.conftest import NEURAL_SMALL

SMALL_LAYERS = (102, 8, 3)


def small_file(tmp_path, name="p.npz", **metadata):
    params = np.zeros(policy.n_params(SMALL_LAYERS), np.float32)
    return policy.save(tmp_path / name, params, SMALL_LAYERS, metadata=metadata or None)


def test_a_file_of_other_layers_is_refused_before_its_parameters_are_read(tmp_path, monkeypatch):
    path = small_file(tmp_path)
    read = []
    real = npz.read
    monkeypatch.setattr(npz, "read", lambda p, keys: read.extend(keys) or real(p, keys))
    sim = Simulator(NEURAL_SMALL)
    name = next(iter(sim.policies))
    with pytest.raises(PolicyError, match=r"p\.npz has layers 102-8-3 tanh but mission policy '.*' needs 102-"):
        sim.run(policies={name: str(path)})
    assert read and "params" not in read


def test_a_member_smaller_than_its_header_declares_is_refused_before_it_is_inflated(tmp_path):
    claim = b"{'descr': '<f4', 'fortran_order': False, 'shape': (400000000,), }"  # 1.6 GB of float32
    with zipfile.ZipFile(small_file(tmp_path)) as source, zipfile.ZipFile(tmp_path / "f.npz", "w") as forged:
        for name in source.namelist():
            member = source.read(name)
            if name == "params.npy":  # the same header length, so the data after it stays where it was
                i, j = member.index(b"{"), member.index(b"\n")
                member = member[:i] + claim.ljust(j - i) + member[j:]
            forged.writestr(name, member)
    with pytest.raises(PolicyError, match=r"f\.npz: cannot read it as a policy \(\.npz\) file: key 'params' is cut "
                                          r"short: its entry holds \d+ bytes, its header declares 1600000\d+"):
        policy.load(tmp_path / "f.npz")


def test_an_encrypted_member_is_one_line(tmp_path):
    data = bytearray(small_file(tmp_path).read_bytes())
    for signature, flag_at in ((b"PK\x03\x04", 6), (b"PK\x01\x02", 8)):  # local and central headers
        start = 0
        while (start := data.find(signature, start)) >= 0:
            data[start + flag_at] |= 0x01  # "encrypted"
            start += 4
    (tmp_path / "e.npz").write_bytes(bytes(data))
    with pytest.raises(PolicyError, match=r"e\.npz: cannot read it as a policy \(\.npz\) file: .*encrypted"):
        policy.load(tmp_path / "e.npz")


def test_a_corrupt_lzma_member_is_one_line(tmp_path):
    source = np.load(small_file(tmp_path))
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_LZMA) as archive:
        for key in source.files:
            member = io.BytesIO()
            np.save(member, source[key])
            archive.writestr(f"{key}.npy", member.getvalue())
    data = bytearray(buffer.getvalue())
    start = data.index(b"params.npy") + len(b"params.npy") + 40  # inside the compressed stream
    data[start : start + 64] = bytes(64)
    (tmp_path / "z.npz").write_bytes(bytes(data))
    with pytest.raises(PolicyError) as info:
        policy.load(tmp_path / "z.npz")
    assert str(info.value).startswith(f"policy file {tmp_path / 'z.npz'}: ") and "\n" not in str(info.value)


# Within the 64 KiB a metadata string may declare (4 bytes a character): a list, and an object holding one.
@pytest.mark.parametrize("text", ["[" * 8000 + "]" * 8000, '{"a":' + "[" * 7990 + "]" * 7990 + "}"])
def test_metadata_nested_8000_deep_is_one_line(tmp_path, text):
    path = small_file(tmp_path)
    with np.load(path) as archive:
        arrays = {k: archive[k] for k in archive.files}
    with open(tmp_path / "deep.npz", "wb") as f:
        np.savez(f, **{**arrays, "metadata": np.str_(text)})
    with pytest.raises(PolicyError, match=r"deep\.npz: metadata must be one JSON object string"):
        policy.load(tmp_path / "deep.npz")


def test_a_non_string_mission_hash_is_one_line(tmp_path):
    path = small_file(tmp_path, mission_sha256=12345, mission="m")
    with pytest.raises(PolicyError, match=r"p\.npz: metadata key 'mission_sha256' must be a string, got int"):
        policy.load(path)
    assert policy.load(small_file(tmp_path, "q.npz", mission_sha256="ab" * 32, mission="m")).metadata["mission"] == "m"
