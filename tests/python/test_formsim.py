"""The Python module against the CLI: the same metrics, the same error lines,
the same traces (docs/python.md)."""

import glob
import math
import json
import os
import subprocess
import sys
import time

import numpy as np
import pytest

import formsim

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCENES = sorted(glob.glob(os.path.join(ROOT, "scenes", "*.yaml")))
BAD = sorted(glob.glob(os.path.join(ROOT, "tests", "bad-scenes", "*.yaml")))
CLI = os.environ.get("FORMSIM_BIN")
needs_cli = pytest.mark.skipif(not CLI, reason="FORMSIM_BIN (the CLI) not given")


def without_wall_time(metrics):
    return {k: v for k, v in metrics.items() if k != "wall_time_s"}


def test_there_are_scenes_to_compare():
    assert len(SCENES) == 22 and len(BAD) > 100


@needs_cli
@pytest.mark.parametrize("path", SCENES, ids=os.path.basename)
def test_run_returns_the_cli_metrics(path, tmp_path):
    out = tmp_path / "m.json"
    subprocess.run([CLI, "run", path, "-q", "--metrics", str(out)], check=False,
                   capture_output=True)
    cli = json.loads(out.read_text())
    mine = formsim.run(path)
    assert mine["wall_time_s"] > 0
    assert without_wall_time(mine) == without_wall_time(cli)


@needs_cli
@pytest.mark.parametrize("path", BAD, ids=os.path.basename)
def test_a_bad_scene_raises_the_cli_line(path):
    cli = subprocess.run([CLI, "run", path, "-q"], capture_output=True, text=True)
    assert cli.returncode == 2
    line = cli.stderr.splitlines()[0]
    with pytest.raises(formsim.SceneError) as raised:
        formsim.load(path)
    assert str(raised.value) == line
    assert isinstance(raised.value, ValueError)
    with open(path, "rb") as f:
        text = f.read()  # bytes: some of these files are not valid UTF-8
    with pytest.raises(formsim.SceneError) as raised:
        formsim.loads(text, path)
    assert str(raised.value) == line


@pytest.mark.parametrize("path", SCENES, ids=os.path.basename)
def test_to_yaml_round_trips(path):
    text = formsim.load(path).to_yaml()
    assert formsim.loads(text, "saved").to_yaml() == text


def test_shipped_name_path_and_scene_run_alike():
    by_name = without_wall_time(formsim.run("paper"))
    assert by_name == without_wall_time(formsim.run(os.path.join(ROOT, "scenes", "paper.yaml")))
    assert by_name == without_wall_time(formsim.run(formsim.load("paper")))
    assert by_name["contacts"] == 0 and by_name["reached_goal"]


def test_set_as_list_or_dict_and_seed():
    as_list = formsim.run("open-field", set=["formation.epsilon=4", "leader.speed=4"], seed=7)
    as_dict = formsim.run("open-field", set={"formation.epsilon": 4, "leader.speed": 4}, seed=7)
    assert without_wall_time(as_list) == without_wall_time(as_dict)
    assert as_list["seed"] == 7
    plain = formsim.run("open-field")
    assert as_list["time_to_goal"] > plain["time_to_goal"]  # slower leader
    with pytest.raises(formsim.SceneError):
        formsim.run("paper", set=["formation.epsilom=5"])


def test_planner_by_name():
    straight = formsim.run("paper", planner="straight")
    assert straight["planner"] == "straight" and straight["contacts"] > 0
    with pytest.raises(ValueError, match="did you mean 'straight'.*free_region, leader_only, straight"):
        formsim.run("paper", planner="straigt")


def test_planners_are_the_registry():
    listed = formsim.planners()
    assert [p["name"] for p in listed] == ["free_region", "leader_only", "straight"]
    assert all(p["help"] and p["options"] == [] for p in listed)
    for p in listed:
        assert formsim.run("open-field", planner=p["name"], set={"time.duration": 0.5})["planner"] == p["name"]
    assert formsim.load("paper").formations[0]["planner"] == "free_region"


@needs_cli
def test_trace_is_the_cli_trace(tmp_path):
    mine, cli = tmp_path / "py.csv", tmp_path / "cli.csv"
    formsim.run("moving-patrol", trace=str(mine))
    subprocess.run([CLI, "run", "moving-patrol", "-q", "--trace", str(cli)], check=True)
    assert mine.read_bytes() == cli.read_bytes()


def test_simulation_steps_and_shows_its_state():
    sim = formsim.Simulation("paper")
    assert sim.agent_ids == ["A1", "A2", "A3"] and sim.time == 0 and not sim.done
    start = sim.poses()
    sim.step(10)
    assert sim.time == pytest.approx(0.1)
    poses = sim.poses()
    assert poses.shape == (3, 3) and poses.dtype == np.float64
    assert poses[0, 0] > start[0, 0]  # the leader drives toward its goal (+x)
    v = sim.velocities()
    # 0.1 s into its ramp from rest at 5 units/s^2 (formation.max_accel's default)
    assert v.shape == (3, 2) and v[0, 0] == pytest.approx(0.5)
    sim.step(100000)  # stops where the run finishes
    assert sim.done and sim.contacts == 0
    assert without_wall_time(sim.metrics()) == without_wall_time(formsim.run("paper"))
    with pytest.raises(ValueError):
        sim.step(-1)


def test_frame_shows_the_planners_reasoning():
    sim = formsim.Simulation("paper")
    sim.step(2700)  # t = 27 s, over the second gate
    f = sim.frame()
    assert f["time"] == pytest.approx(27.0) and f["steps"] == 2700
    assert f["step"].startswith("Step ")
    assert f["free_region"].shape == (4, 2)  # the rectangle's corners
    assert len(f["sensed_points"]) > 100 and f["sensed_points"].shape[1] == 2
    assert -np.pi <= f["chosen_heading"] <= np.pi
    assert len(f["planners"]) == 1 and f["planners"][0]["step"] == f["step"]
    multi = formsim.Simulation("multi-crossing")
    multi.step(10)
    assert len(multi.frame()["planners"]) == 2


@pytest.mark.skipif(not CLI, reason="render needs the UI (FORMSIM_BIN marks a UI build)")
def test_render_draws_the_frame():
    sim = formsim.Simulation("paper")
    blank = sim.render(320, 180)
    assert blank.shape == (180, 320, 3) and blank.dtype == np.uint8
    colours = {tuple(p) for p in blank.reshape(-1, 3)[::7]}
    assert len(colours) > 20  # background, grid, obstacles, agents, text
    sim.step(500)
    moved = sim.render(320, 180)
    assert (moved != blank).any()
    assert sim.render(640, 360).shape == (360, 640, 3)  # another size, then on stepping
    sim.step(10)
    assert sim.render(640, 360).shape == (360, 640, 3)
    with pytest.raises(ValueError):
        sim.render(10, 10)


def test_external_planner_moves_the_leader_as_commanded():
    sim = formsim.Simulation("open-field", planner="external")
    formation = sim.scene.formations[0]
    assert formation["leader"] == "A1" and len(formation["goal"]) == 2
    start = sim.poses()[0].copy()
    sim.step(50)  # no command yet: the leader stands
    assert np.allclose(sim.poses()[0], start, atol=1e-6)
    followers = sim.poses()[1:, :2].copy()
    sim.command("A1", 4.0, 0.0)
    sim.step(100)  # 1 s straight on at 4 units/s
    moved = sim.poses()[0] - start
    # The followers follow by their own laws (eqs. 2-3).
    assert (np.linalg.norm(sim.poses()[1:, :2] - followers, axis=1) > 1.0).all()
    assert math.hypot(moved[0], moved[1]) == pytest.approx(4.0, rel=0.02)
    assert moved[2] == pytest.approx(0.0, abs=1e-3)
    sim.command("A1", 100.0, 100.0)  # saturated as a planner's command is
    sim.step(1)
    v = sim.velocities()[0]
    assert v[0] == pytest.approx(formation["max_speed"])
    assert v[1] < 100.0
    assert sim.metrics()["planner"] == "external"
    with pytest.raises(KeyError):
        sim.command("A2", 1.0, 0.0)  # a follower is no leader
    with pytest.raises(ValueError):
        formsim.Simulation("paper").command("A1", 1.0, 0.0)
    with pytest.raises(ValueError):
        formsim.run("paper", planner="external")


def test_the_python_planner_example_drives_the_paper_scene():
    example = os.path.join(ROOT, "examples", "python_planner.py")
    out = subprocess.run([sys.executable, example], capture_output=True, text=True, check=True,
                         env={**os.environ}).stdout
    rows = [line for line in out.splitlines() if line.startswith(("potential", "free region"))]
    assert len(rows) == 2
    assert "external" in rows[0] and "free_region" in rows[1]
    assert rows[0].split()[4] == "0"  # its potential field touches nothing on the paper scene


@needs_cli
def test_the_dask_sweep_gives_the_cli_sweeps_rows(tmp_path):
    pytest.importorskip("dask.distributed")
    args = ["paper", "--set", "formation.epsilon=2,3,4,5", "--seeds", "1..2"]
    subprocess.run([CLI, "sweep", *args, "-q", "--out", str(tmp_path / "cli")], check=True,
                   capture_output=True)
    example = os.path.join(ROOT, "examples", "dask_sweep.py")
    subprocess.run([sys.executable, example, *args, "--workers", "2", "--out",
                    str(tmp_path / "dask")], check=True, capture_output=True)

    def rows(path):
        lines = [line.split(",") for line in path.read_text().splitlines()]
        wall = lines[0].index("wall_time_s")
        return [fields[:wall] + fields[wall + 1:] for fields in lines]

    cli, dask = rows(tmp_path / "cli" / "results.csv"), rows(tmp_path / "dask" / "results.csv")
    assert len(cli) == 9 and dask == cli  # the header and 8 runs, in the same order
    bad = subprocess.run([sys.executable, example, "paper", "--set", "formation.epsilon=1:2:0",
                          "--out", str(tmp_path / "bad")], capture_output=True, text=True)
    assert bad.returncode == 2 and "formation.epsilon" in bad.stderr
    assert not (tmp_path / "bad" / "results.csv").exists()


def test_long_calls_let_other_threads_run():
    # While run(), step(n) and render() work, the GIL is free: another Python
    # thread runs and sees the call in progress. With a switch interval far
    # longer than the calls, a thread holding the GIL is not interrupted
    # before it clears `inside`, so with the GIL held it is never seen set.
    import threading
    inside, seen = [None], {}
    started = threading.Event()

    def worker():
        sim = formsim.Simulation("paper")
        started.set()
        for name, call in (("run", lambda: formsim.run("paper")),
                           ("step", lambda: sim.step(3000)),
                           ("render", lambda: [sim.render(640, 360) for _ in range(5)])):
            inside[0] = name
            call()
            inside[0] = None

    old = sys.getswitchinterval()
    sys.setswitchinterval(1.0)
    try:
        t = threading.Thread(target=worker)
        t.start()
        started.wait()
        while t.is_alive():
            if inside[0]:
                seen[inside[0]] = seen.get(inside[0], 0) + 1
            time.sleep(0)  # hand the GIL over, as a waiting thread would
        t.join()
    finally:
        sys.setswitchinterval(old)
    expected = {"run", "step"} | ({"render"} if CLI else set())
    assert expected <= set(seen), seen


@needs_cli
def test_run_writes_the_video_the_cli_writes(tmp_path):
    video = tmp_path / "paper.mp4"
    m = formsim.run("paper", video=str(video))
    assert without_wall_time(m) == without_wall_time(formsim.run("paper"))
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-show_entries",
                            "stream=width,height,nb_read_frames", "-of", "csv=p=0", str(video)],
                           capture_output=True, text=True, check=True).stdout.strip()
    width, height, frames = (int(x) for x in probe.split(","))
    assert (width, height) == (1280, 720)
    assert abs(frames - m["sim_time"] * 30) <= 1  # 30 frames per simulated second
