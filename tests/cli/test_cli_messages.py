"""What the commands say: the files they wrote, a foreign policy as one warning line, did-you-mean for
every name a user types, and a --help that shows every default and the flags' real meaning."""

import subprocess
import sys
from pathlib import Path

import pytest

from swarm_evolve.cli import evolve, match, replay, run
from swarm_evolve.cli.common import default_workers

ROOT = Path(__file__).resolve().parents[2]
BIN = Path(sys.executable).parent
POLICY = str(ROOT / "policies" / "base_attack.npz")
TRAIN_MISSION = str(ROOT / "tests" / "train" / "missions" / "train_small.yaml")
TUNED = ROOT / "tests" / "layout" / "missions" / "tuned.yaml"


def command(name: str, *args: str, cwd=None) -> subprocess.CompletedProcess:
    return subprocess.run([str(BIN / name), *args], capture_output=True, text=True, timeout=300, cwd=cwd)


def one_error(done: subprocess.CompletedProcess) -> str:
    assert done.returncode == 2, done.stdout + done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    return lines[0]


# -- the files written ------------------------------------------------------------------------------

def test_swarm_run_says_which_files_it_wrote(tmp_path):
    replay_file, drawing = tmp_path / "r.npz", tmp_path / "r.html"
    done = command("swarm-run", "base_attack_small", "--record", str(replay_file), "--render", str(drawing))
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[-2:] == [f"wrote {replay_file}", f"wrote {drawing}"]
    assert replay_file.is_file() and drawing.is_file()


def test_with_json_the_files_written_go_to_stderr(tmp_path):
    import json

    done = command("swarm-run", "base_attack_small", "--json", "--record", str(tmp_path / "r.npz"))
    assert json.loads(done.stdout)["mission"] == "base_attack_small"
    assert done.stderr.strip() == f"wrote {tmp_path / 'r.npz'}"


def test_swarm_evolve_plot_says_which_file_it_wrote(tmp_path):
    trained = command("swarm-evolve", TRAIN_MISSION, "--out", str(tmp_path / "run"), "--iterations", "1",
                      "--population", "4", "--workers", "1", "--quiet")
    assert trained.returncode == 0, trained.stderr
    done = command("swarm-evolve", "plot", str(tmp_path / "run"), "--out", str(tmp_path / "curves.png"))
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == f"wrote {tmp_path / 'curves.png'}"


# -- warnings ---------------------------------------------------------------------------------------

def test_a_policy_trained_on_another_mission_is_one_warning_line():
    done = command("swarm-run", "base_attack", "--policy", f"blue={POLICY}", "-O", "run.duration=5")
    assert done.returncode == 0, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"warning: policy file {POLICY} was trained on another mission")
    assert "UserWarning" not in done.stderr and ".py:" not in done.stderr


# -- did you mean ------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["swarm-run", "swarm-match", "swarm-evolve"])
def test_a_misspelt_mission_name_suggests_the_packaged_one(name, tmp_path):
    extra = {"swarm-match": ["--policy", f"blue={POLICY}"], "swarm-evolve": ["--out", str(tmp_path / "run")]}
    line = one_error(command(name, "base_atack_small", *extra.get(name, []), cwd=tmp_path))
    assert "(did you mean 'base_attack_small'?)" in line and "swarm-run --list-missions" in line


def test_a_misspelt_team_in_an_override_suggests_the_team():
    line = one_error(command("swarm-run", "base_attack_small", "-O", "teams.bleu.base_radius=3"))
    assert "teams has no entry named 'bleu' (did you mean 'blue'?)" in line and "blue, red" in line


def test_a_misspelt_algorithm_option_suggests_the_option(tmp_path):
    line = one_error(command("swarm-evolve", TRAIN_MISSION, "--out", str(tmp_path / "run"), "--option",
                             "weight_deca=0.1"))
    assert "(did you mean 'weight_decay' for 'weight_deca'?)" in line


def test_a_member_file_given_as_a_team_policy_says_to_give_it_alone(tmp_path):
    from swarm_evolve.layout import mission_layout
    from swarm_evolve.layout.files import save_member
    from swarm_evolve.sim import Simulator

    layout = mission_layout(Simulator(str(TUNED)))
    member = save_member(tmp_path / "best.npz", layout, layout.initial())
    line = one_error(command("swarm-run", str(TUNED), "--policy", f"blue={member}"))
    assert f"{member} is a member file" in line and f"give it alone: --policy {member}" in line
    assert command("swarm-run", str(TUNED), "--policy", str(member)).returncode == 0


@pytest.mark.parametrize("kind", ["policy", "member"])
def test_swarm_replay_given_a_policy_or_member_file_says_how_to_draw_it(kind, tmp_path):
    if kind == "policy":
        path = POLICY
    else:
        from swarm_evolve.layout import mission_layout
        from swarm_evolve.layout.files import save_member
        from swarm_evolve.sim import Simulator

        layout = mission_layout(Simulator(str(TUNED)))
        path = str(save_member(tmp_path / "best.npz", layout, layout.initial()))
    line = one_error(command("swarm-replay", path, "--out", str(tmp_path / "x.gif")))
    assert f"is a {kind} file, not a replay" in line and "--record REPLAY.npz" in line


def test_list_plugins_takes_a_kind():
    done = command("swarm-run", "--list-plugins", "safety")
    assert done.returncode == 0, done.stderr
    kinds = [line for line in done.stdout.splitlines() if line and not line.startswith(" ")]
    assert kinds == ["safety:"] and "avoidance" in done.stdout and "retreat" in done.stdout
    everything = command("swarm-run", "--list-plugins").stdout
    assert "motion:" in everything and "safety:" in everything
    line = one_error(command("swarm-run", "--list-plugins", "safty"))
    assert "(did you mean 'safety'?)" in line


# -- --help ------------------------------------------------------------------------------------------

PARSERS = [run.build_parser, match.build_parser, replay.build_parser, evolve.build_parser, evolve.plot_parser]


@pytest.mark.parametrize("parser", PARSERS, ids=lambda p: p.__module__.rsplit(".", 1)[1] + "." + p.__name__)
def test_help_shows_every_default(parser):
    parser = parser()
    formatter = parser._get_formatter()
    for action in parser._actions:
        if not action.option_strings or action.nargs == 0:
            continue  # positionals and flags
        text = formatter._get_help_string(action) % {"default": action.default}
        assert "default" in text or "required" in text, f"{parser.prog} {action.option_strings[0]}: {text}"


def test_out_is_marked_required():
    help_of = {a.dest: a.help for a in evolve.build_parser()._actions}
    assert "required" in help_of["out"]
    assert next(a for a in replay.build_parser()._actions if a.dest == "out").required


def test_the_policy_flag_of_swarm_evolve_takes_a_name_and_points_to_init():
    action = next(a for a in evolve.build_parser()._actions if a.dest == "policy")
    assert action.metavar == "BLOCK" and "not a file" in action.help and "--init" in action.help


def test_workers_have_one_default_in_every_command():
    from swarm_evolve.train import TrainConfig

    helps = {next(a for a in p()._actions if a.dest == "workers").help for p in (evolve.build_parser, match.build_parser)}
    assert len(helps) == 1 and f"{default_workers()} here" in helps.pop()
    assert TrainConfig(mission="m", out="o").workers == default_workers()


def test_resume_help_and_its_error_list_the_same_settings(tmp_path):
    out = tmp_path / "run"
    base = [TRAIN_MISSION, "--out", str(out), "--iterations", "1", "--population", "4", "--workers", "1", "--quiet"]
    assert command("swarm-evolve", *base).returncode == 0
    line = one_error(command("swarm-evolve", *base, "--resume", "--seed", "5"))
    in_error = line.split("only ", 1)[1].split(" may change", 1)[0].split(", ")
    action = next(a for a in evolve.build_parser()._actions if a.dest == "resume")
    in_help = action.help.split("only ", 1)[1].split(" may be", 1)[0].split(", ")
    assert in_help == [f"--{key.replace('_', '-')}" for key in in_error]
    assert "--backend" in in_help and "--deadline" in in_help
