"""Runners for RayPool tests. Actors import them by name, so they live in a module of their own (a test
module's name depends on how pytest imported it)."""

import os
import time

from swarm_evolve.evaluate import rollout


def stall_once_at(folder, sim, members, seeds, gains):
    """The first actor to claim `folder`/go writes its pid to `folder`/pid and stalls, to be killed."""
    try:
        os.remove(os.path.join(folder, "go"))
    except FileNotFoundError:
        return rollout(sim, members, seeds, gains)
    with open(os.path.join(folder, "pid.tmp"), "w") as f:
        f.write(str(os.getpid()))
    os.replace(os.path.join(folder, "pid.tmp"), os.path.join(folder, "pid"))
    time.sleep(30)
    raise AssertionError("this actor should have been killed")


def straggle_at(seed, seconds, sim, members, seeds, gains):
    """The rollout holding episode `seed` takes `seconds` longer: a straggler."""
    if seed in seeds:
        time.sleep(seconds)
    return rollout(sim, members, seeds, gains)


def note_pid(folder, sim, members, seeds, gains):
    """Records which process ran a rollout: an empty file `folder`/PID."""
    open(os.path.join(folder, str(os.getpid())), "w").close()
    return rollout(sim, members, seeds, gains)
