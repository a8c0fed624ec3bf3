"""What RayPool adds to the evaluator suite (issue #14): the same bits as LocalPool, an actor killed by its
pid mid-call, deadlines and their skipped samples, the training loop and the command line on Ray."""

import functools
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve.evaluate import Distribution, EpisodeJob, LocalPool, SeededMember
from swarm_evolve.evaluate.ray_pool import MAX_EPISODES, MIN_EPISODES, RayPool, chunk_jobs
from swarm_evolve.layout import policy_layout
from swarm_evolve.sim import Simulator
from swarm_evolve.train import TIMING_COLUMNS, TrainConfig, Trainer
from swarm_evolve.train.run_folder import load_checkpoint
from swarm_evolve.train.skipped import told_fitness
from tests.evaluate.ray_runners import note_pid, stall_once_at, straggle_at

MISSION = Path(__file__).parents[1] / "train" / "missions" / "train_small.yaml"


@pytest.fixture(scope="module")
def sides():
    return {"blue": policy_layout(Simulator(MISSION), "attack")}


@pytest.fixture(scope="module")
def distribution(sides):
    size = sides["blue"].size
    return Distribution(np.random.default_rng(2).normal(0.0, 0.3, size), np.full(size, 0.2))


def jobs(n, episodes):
    return [EpisodeJob(i, "blue", SeededMember(7 + i // 2, 1.0 - 2.0 * (i % 2)),
                       tuple(range(episodes * i, episodes * (i + 1)))) for i in range(n)]


def scores(results):
    return [None if r is None else (r.index, r.scores, r.stats) for r in results]


@pytest.fixture(scope="module")
def reference(sides, distribution):
    """LocalPool's results for the jobs these tests run: what every Ray run must give."""
    with LocalPool(sides, 1) as pool:
        return scores(pool.evaluate(jobs(6, 10), {"blue": distribution}))


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="network namespaces are Linux's")
def test_the_test_cluster_sees_no_network_but_the_loopback(ray_cluster):
    import socket

    assert [name for _, name in socket.if_nameindex()] == ["lo"]
    assert ray_cluster.get(ray_cluster.remote(lambda: [n for _, n in socket.if_nameindex()]).remote()) == ["lo"]


def test_chunks_hold_10_to_50_episodes_and_shrink_towards_the_end():
    for n, episodes, actors in ((300, 1, 2), (300, 1, 16), (300, 4, 2), (7, 2, 2)):
        chunks = chunk_jobs(jobs(n, episodes), actors)
        sizes = [sum(len(j.seeds) for j in chunk) for chunk in chunks]
        assert [j for chunk in chunks for j in chunk] == jobs(n, episodes)
        assert all(MIN_EPISODES <= s <= MAX_EPISODES for s in sizes[:-1]), sizes
        assert sizes[-1] <= MAX_EPISODES
        assert sizes == sorted(sizes, reverse=True), sizes  # the last chunks, which the actors end on, are small
    sizes = [sum(len(j.seeds) for j in chunk) for chunk in chunk_jobs(jobs(300, 1), 2)]
    assert sizes[0] == 38 and sizes[-2] == MIN_EPISODES  # a quarter of an actor's share, then down to 10


@pytest.mark.parametrize("actors", [1, 2])
def test_ray_gives_local_pools_bits(ray_cluster, sides, distribution, reference, actors):
    with RayPool(sides, actors) as pool:
        assert scores(pool.evaluate(jobs(6, 10), {"blue": distribution})) == reference


def test_every_actor_gets_a_chunk_before_any_gets_a_second(ray_cluster, sides, distribution, tmp_path):
    # 20 one-episode jobs are two chunks of 10: one for each actor, not both queued on the first.
    with RayPool(sides, 2, runner=functools.partial(note_pid, str(tmp_path))) as pool:
        assert len(chunk_jobs(jobs(20, 1), 2)) == 2
        pool.evaluate(jobs(20, 1), {"blue": distribution})
        assert sorted(int(p.name) for p in tmp_path.iterdir()) == sorted(pool.pids())


def test_an_actor_killed_by_its_pid_mid_call_changes_nothing(ray_cluster, sides, distribution, reference,
                                                             tmp_path):
    (tmp_path / "go").write_text("")
    with RayPool(sides, 2, runner=functools.partial(stall_once_at, str(tmp_path))) as pool:
        out = {}
        call = threading.Thread(target=lambda: out.update(results=pool.evaluate(jobs(6, 10),
                                                                                {"blue": distribution})))
        call.start()
        pid_file = tmp_path / "pid"
        for _ in range(200):
            if pid_file.exists():
                break
            time.sleep(0.05)
        pid = int(pid_file.read_text())
        os.kill(pid, signal.SIGKILL)
        call.join(timeout=60)
        assert pool.restarts == 1 and pid not in pool.pids()
        assert scores(out["results"]) == reference


def test_a_deadline_skips_the_straggler_and_nothing_else(ray_cluster, sides, distribution, reference):
    # One job per chunk (10 episodes each); the last job's rollout stalls 4 s, past the 1.5 s deadline.
    stalled = jobs(6, 10)[-1].seeds[0]
    with RayPool(sides, 2, runner=functools.partial(straggle_at, stalled, 4.0), deadline=1.5) as pool:
        started = time.perf_counter()
        first = pool.evaluate(jobs(6, 10), {"blue": distribution})
        assert time.perf_counter() - started < 3.5
        assert scores(first) == reference[:5] + [None]
        assert pool.last_call["skipped_jobs"] == 1
        # The straggling actor is still busy: the next call runs on the other one, and misses nothing
        # but what stalls again.
        assert scores(pool.evaluate(jobs(5, 10), {"blue": distribution})) == reference[:5]


def test_a_deadline_never_skips_more_than_half_the_jobs(ray_cluster, sides, distribution, reference):
    stalled = jobs(6, 10)[0].seeds[0]
    with RayPool(sides, 1, runner=functools.partial(straggle_at, stalled, 1.0), deadline=0.01) as pool:
        results = pool.evaluate(jobs(6, 10), {"blue": distribution})
    done = [r for r in scores(results) if r is not None]
    assert len(done) >= 3 and done == [r for r in reference if r[0] in {d[0] for d in done}]


def test_skipped_samples_are_told_the_median_and_mirrored_pairs_go_whole():
    told = told_fitness([1.0, None, 3.0, 4.0, 5.0, 9.0], mirrored=True)
    assert told.tolist() == [4.5, 4.5, 3.0, 4.0, 5.0, 9.0]  # median of the two complete pairs
    assert told_fitness([1.0, None, 3.0, 8.0], mirrored=False).tolist() == [1.0, 3.0, 3.0, 8.0]
    with pytest.raises(ValueError, match="every sample was skipped"):
        told_fitness([None, 2.0], mirrored=True)


def test_training_on_ray_repeats_local_training(ray_cluster, tmp_path):
    def config(out, **changes):
        return TrainConfig(mission=str(MISSION), out=str(out), iterations=2, population=6, sigma=0.1, lr=0.05,
                           seed=3, test_every=2, test_episodes=2, **changes)

    def untimed(rows):
        return [{k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in rows]

    local = Trainer(config(tmp_path / "local", workers=1), progress=False).run()
    on_ray = Trainer(config(tmp_path / "ray", workers=2, backend="ray"), progress=False).run()
    assert untimed(on_ray) == untimed(local) and [r["skipped"] for r in on_ray] == [0.0, 0.0]
    assert load_checkpoint(tmp_path / "ray")["skipped"].tolist() == [0.0, 0.0]


def evolve(*args, **env):
    exe = Path(sys.executable).with_name("swarm-evolve")
    return subprocess.run([str(exe), str(MISSION), "--iterations", "1", "--quiet", *args], capture_output=True,
                          text=True, timeout=120, env={**os.environ, **env})


@pytest.mark.parametrize("args, fragment", [
    (("--backend", "ray", "--address", "127.0.0.1:1"), "--address 127.0.0.1:1: no Ray cluster reachable there"),
    (("--backend", "ray", "--address", "nowhere"), "expected auto or HOST:PORT"),
    (("--deadline", "5"), "deadline: only the ray backend takes it"),
    (("--backend", "ray", "--deadline", "-1"), "deadline: expected a number of seconds >= 0"),
])
def test_bad_ray_settings_exit_2_with_one_line(tmp_path, args, fragment):
    if "ray" in args:  # without Ray installed, the CLI stops earlier, at "the ray backend needs Ray"
        pytest.importorskip("ray")
    done = evolve("--out", str(tmp_path / "run"), *args)
    assert done.returncode == 2, done.stdout + done.stderr
    assert done.stderr.strip().splitlines() == [f"error: {done.stderr.strip()[7:]}"]
    assert fragment in done.stderr


def test_without_ray_installed_the_backend_is_one_error_line(tmp_path, monkeypatch, capsys):
    from swarm_evolve.cli.evolve import main

    monkeypatch.setitem(sys.modules, "ray", None)  # import ray now raises ImportError
    assert main([str(MISSION), "--backend", "ray", "--out", str(tmp_path / "run"), "--quiet"]) == 2
    assert capsys.readouterr().err == ("error: the ray backend needs Ray; install it with: "
                                       "pip install 'swarm-evolve[ray]'\n")
