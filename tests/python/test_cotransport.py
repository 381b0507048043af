"""The cotransport Python module against the command line's own outputs
(docs/python.md). Run by ctest (label `python`) through run_python_test.sh,
from an empty working folder, with COTRANSPORT_SOURCE_DIR and
COTRANSPORT_BINARY set."""

import copy
import filecmp
import json
import os
import subprocess
import tempfile
import threading
import time
import unittest
import warnings
from pathlib import Path

import numpy as np

import cotransport as ct

SOURCE = Path(os.environ["COTRANSPORT_SOURCE_DIR"])
BINARY = os.environ["COTRANSPORT_BINARY"]
SCENARIOS = SOURCE / "assets" / "scenarios"
PAPER_2 = SCENARIOS / "paper-2-box-4-asymmetric.json"
# Decimals of the trajectory file's frames (docs/trajectory-format.md): what
# a run read back may differ by from the run in memory, half a unit of the last.
WRITTEN_DECIMALS = {"t": 9, "payload_orientation": 9, "reference_rotation": 9, "lyapunov": 9}
# Quaternions are normalised again as read: up to about one more unit.
QUATERNIONS = ("payload_orientation", "reference_rotation")


def written_tolerance(key):
    return (2.0 if key in QUATERNIONS else 0.5) * 10.0 ** -WRITTEN_DECIMALS.get(key, 6) * (1 + 1e-9)


def cli(*args, check=True):
    return subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, check=check)


def short(path, seconds):
    """The scenario at `path`, `seconds` long."""
    return ct.load_scenario(path).with_values({"simulation.duration": seconds})


class PD:
    """The built-in `pd`, written as controllers/pd_controller.cpp computes it."""

    def __init__(self, params):
        self.kp, self.kd = params["kp"], params["kd"]

    def compute(self, s):
        return -self.kd * s.velocity - self.kp * (s.position - s.target_position), (0.0, 0.0, 0.0)


class TempDir(unittest.TestCase):
    def setUp(self):
        self._dir = tempfile.TemporaryDirectory()
        self.dir = Path(self._dir.name)

    def tearDown(self):
        self._dir.cleanup()


class RunsAsArrays(TempDir):
    def assert_same_folders(self, a, b):
        names = sorted(os.listdir(a))
        self.assertEqual(names, sorted(os.listdir(b)))
        _, mismatch, errors = filecmp.cmpfiles(a, b, names, shallow=False)
        self.assertEqual((mismatch, errors), ([], []))

    def assert_matches_file(self, run, file):
        """The run's arrays and dicts against the trajectory file's, to its written precision."""
        document = json.loads(Path(file).read_text())
        frames = document["frames"]
        self.assertEqual(set(run.frames), set(frames) - {"count"})
        for key, array in run.frames.items():
            if array.dtype == object or key == "clearance_pair":
                continue
            written = np.array([np.nan if v is None else v for v in frames[key]] if key == "lyapunov" else frames[key])
            self.assertEqual(array.shape, written.shape, key)
            tolerance = 0.5 * 10.0 ** -WRITTEN_DECIMALS.get(key, 6) * (1 + 1e-9)
            np.testing.assert_allclose(array, written, rtol=0, atol=tolerance, err_msg=key)
        self.assertEqual(run.summary, document["summary"])
        self.assertEqual(run.scenario, document["scenario"])

    def test_simulate_writes_the_bytes_of_a_cli_run(self):
        # Between them every frames column: grip loads, obstacles and contacts,
        # robot effects, a moving and turning reference, robot torques.
        for name in ("paper-2-box-4-asymmetric.json", "obstacle-wall-contact.json", "astrobee-3-box-6-fault.json",
                     "attitude-2-box-turn.json"):
            with self.subTest(name):
                cli("run", SCENARIOS / name, "--out", self.dir / "cli" / name, "--no-video")
                run = ct.simulate(ct.load_scenario(SCENARIOS / name))
                file = run.write(self.dir / "py" / name)
                self.assertEqual(file.name, name.replace(".json", ".trajectory.json"))
                self.assert_same_folders(self.dir / "cli" / name, self.dir / "py" / name)
                self.assert_matches_file(run, file)

    def test_read_trajectory_gives_back_the_run(self):
        run = ct.simulate(ct.load_scenario(SCENARIOS / "obstacle-wall-contact.json"))
        back = ct.read_trajectory(run.write(self.dir))
        self.assertEqual(set(back.frames), set(run.frames))
        for key, array in run.frames.items():
            if array.dtype == object:
                self.assertEqual(len(back.frames[key]), len(array))
                continue
            tolerance = written_tolerance(key)
            np.testing.assert_allclose(back.frames[key], array, rtol=0, atol=tolerance, err_msg=key)
        self.assertEqual(back.summary, run.summary)
        self.assertEqual(back.scenario, run.scenario)
        np.testing.assert_allclose(back.error, run.error, rtol=0, atol=1e-6)

    def test_arrays_have_the_documented_shapes_and_are_read_only(self):
        run = ct.simulate(short(PAPER_2, 10))
        frames = len(run.t)
        self.assertEqual(run.t.dtype, np.float64)
        self.assertEqual(run.payload_position.shape, (frames, 3))
        self.assertEqual(run.payload_orientation.shape, (frames, 4))
        self.assertEqual(run.robot_positions.shape, (frames, 4, 3))
        self.assertEqual(run.frames["grip_forces"].shape, (frames, 4, 3))
        target = np.array(run.scenario["target"])
        np.testing.assert_array_equal(run.error, run.payload_position - target)
        with self.assertRaises(ValueError):
            run.payload_position[0, 0] = 1.0

    def test_with_values_sets_campaign_key_paths(self):
        base = ct.load_scenario(PAPER_2)
        changed = base.with_values({"controller.kp": 1.0, "robots.0.position.0": 0.9})
        self.assertEqual(changed.to_dict()["controller"]["kp"], 1.0)
        self.assertEqual(changed.to_dict()["robots"][0]["position"][0], 0.9)
        self.assertEqual(base.to_dict()["controller"]["kp"], 0.5)
        with self.assertRaisesRegex(ct.ScenarioError, r"robots\.9\.position: key path is not in the scenario"):
            base.with_values({"robots.9.position": [0, 0, 0]})

    def test_bad_input_raises_the_cli_message(self):
        document = json.loads(PAPER_2.read_text())
        document["controller"]["kp"] = -1
        bad = self.dir / "bad.json"
        bad.write_text(json.dumps(document))
        result = cli("run", bad, "--out", self.dir / "out", "--no-video", check=False)
        self.assertEqual(result.returncode, 2)
        with self.assertRaises(ct.ScenarioError) as raised:
            ct.load_scenario(bad)
        self.assertIsInstance(raised.exception, ValueError)
        self.assertEqual("error: " + str(raised.exception) + "\n", result.stderr)
        with self.assertRaisesRegex(ct.ScenarioError, r"^<dict>: controller\.kp: "):
            ct.scenario_from_dict(document)
        with self.assertRaisesRegex(ct.ScenarioError, r"^good\.json: controller\.kp: "):
            ct.scenario_from_dict(document, source="good.json")

    def test_warnings_go_to_python_warnings_with_their_codes(self):
        one_robot = ct.load_scenario(PAPER_2).with_values(
            {"robots": [json.loads(PAPER_2.read_text())["robots"][0]], "simulation.duration": 5})
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            run = ct.simulate(one_robot)
        self.assertEqual([w.message.code for w in caught], run.summary["warning_codes"])
        self.assertIn("degenerate_team", run.summary["warning_codes"])
        self.assertTrue(all(issubclass(w.category, ct.RunWarning) for w in caught))
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ct.simulate(ct.load_scenario(PAPER_2))
        self.assertEqual(caught, [])

    def test_the_engine_steps_without_the_gil(self):
        scenario = ct.load_scenario(PAPER_2)
        call = []

        def worker():
            start = time.perf_counter()
            ct.simulate(scenario)
            call.extend([start, time.perf_counter()])

        thread = threading.Thread(target=worker)
        ticks = []
        thread.start()
        while thread.is_alive():
            ticks.append(time.perf_counter())
        thread.join()
        # Holding the GIL, the engine would keep this thread from running
        # at all during its middle half, however loaded the machine.
        start, end = call
        quarter = (end - start) / 4
        self.assertTrue(any(start + quarter < t < end - quarter for t in ticks))

    def test_version_is_the_cli_version(self):
        self.assertEqual(cli("--version").stdout, f"cotransport {ct.__version__}\n")


class PythonLaws(TempDir):
    def test_a_python_pd_gives_the_frames_of_builtin_pd(self):
        for name in ("paper-2-box-4-asymmetric.json", "waypoint-tour-pd.json"):
            with self.subTest(name):
                scenario = short(SCENARIOS / name, 30)
                builtin, python = ct.simulate(scenario), ct.simulate(scenario, controller=PD)
                self.assertEqual(set(builtin.frames), set(python.frames))
                # V (Eq. 16) is the PD theory's, which a Python law has not: NaN throughout.
                self.assertTrue(np.isnan(python.frames["lyapunov"]).all())
                for key, expected in builtin.frames.items():
                    if key == "lyapunov":
                        continue
                    # 1e-12 of the column's scale: the same operations in the
                    # same order give the same doubles; this leaves room for
                    # a last-bit difference only.
                    scale = max(np.abs(expected).max(), 1e-300)
                    np.testing.assert_allclose(python.frames[key], expected, rtol=0, atol=1e-12 * scale,
                                               err_msg=key)
                self.assertEqual(python.scenario["controller"],
                                 {"type": "python", "class": f"{__name__}.{PD.__qualname__}",
                                  "params": {"kd": scenario.to_dict()["controller"]["kd"],
                                             "kp": scenario.to_dict()["controller"]["kp"]}})
                self.assertNotEqual(python.scenario["controller"], builtin.scenario["controller"])

    def test_each_robot_gets_its_own_instance_that_sees_only_its_own_sensing(self):
        made = []

        class Recorder(PD):
            def __init__(self, params):
                super().__init__(params)
                self.seen = {}
                made.append(self)

            def compute(self, s):
                # Frame times are written to 9 decimals (time_as_written).
                self.seen[round(s.time, 9)] = (s.position.copy(), sorted(a for a in dir(s) if not a.startswith("_")))
                return super().compute(s)

        run = ct.simulate(short(PAPER_2, 5), controller=Recorder)
        self.assertEqual(len(made), 4)
        fields = sorted(["time", "position", "velocity", "orientation", "angular_velocity", "initial_orientation",
                         "target_position", "target_velocity", "target_rotation", "target_angular_velocity",
                         "has_grip", "grip_force", "grip_torque", "obstacle_count", "obstacle_points"])
        for robot, law in enumerate(made):
            matched = 0
            for k, t in enumerate(run.t):
                if t in law.seen:
                    position, names = law.seen[t]
                    self.assertEqual(names, fields)
                    np.testing.assert_array_equal(position, run.robot_positions[k, robot])
                    matched += 1
            self.assertEqual(matched, len(run.t), robot)

    def test_grip_readings_only_with_grip_sensing(self):
        seen = []

        class Grips(PD):
            def compute(self, s):
                seen.append((s.has_grip, None if s.grip_force is None else s.grip_force.shape,
                             None if s.grip_torque is None else s.grip_torque.shape, s.obstacle_points.shape))
                return super().compute(s)

        with_grip = ct.load_scenario(SCENARIOS / "plugin" / "grip-sensing-my-pd.json")
        ct.simulate(with_grip.with_values({"simulation.duration": 1}), controller=Grips)
        self.assertEqual(set(seen), {(True, (3,), (3,), (0, 3))})
        seen.clear()
        ct.simulate(short(PAPER_2, 1), controller=Grips)
        self.assertEqual(set(seen), {(False, None, None, (0, 3))})

    def test_sensing_arrays_are_copies_the_law_cannot_change(self):
        kept = []

        class Keeper(PD):
            def compute(self, s):
                kept.append(s.position)
                with self.assertRaises(ValueError):
                    s.position[0] = 0.0
                return super().compute(s)

        Keeper.assertRaises = self.assertRaises
        ct.simulate(short(PAPER_2, 1), controller=Keeper)
        self.assertFalse(np.array_equal(kept[0], kept[-4]))

    def test_a_law_that_raises_stops_the_run_naming_robot_and_time(self):
        original = ZeroDivisionError("the law's own failure")

        class Raises(PD):
            def __init__(self, params):
                super().__init__(params)
                self.robot = Raises.made = getattr(Raises, "made", -1) + 1

            def compute(self, s):
                if self.robot == 2 and s.time >= 1.0:
                    raise original
                return super().compute(s)

        with self.assertRaises(ct.ControllerError) as raised:
            ct.simulate(ct.load_scenario(PAPER_2), controller=Raises)
        error = raised.exception
        self.assertIs(error.__cause__, original)
        self.assertEqual((error.robot, error.time), (2, 1.0))
        law = f"{__name__}.{Raises.__qualname__}"
        self.assertEqual(str(error), f"{PAPER_2}: controller (python {law}): robot 2: python law "
                         f"{law}: compute raised ZeroDivisionError at t = 1.000000 s: the law's own failure")

    def test_bad_returns_stop_the_run_with_the_cli_message(self):
        returns = {
            "nan": ((np.nan, 0.0, 0.0), (0.0, 0.0, 0.0)),
            "shape": ((0.0, 0.0), (0.0, 0.0, 0.0)),
            "one": np.zeros(3),
        }
        messages = {
            "nan": "compute returned a non-finite force or torque at t = 1.000000 s",
            "shape": "compute returned ((0.0, 0.0), (0.0, 0.0, 0.0)) at t = 1.000000 s, not (force, torque) of 3 "
                     "numbers each",
            "one": "compute returned array([0., 0., 0.]) at t = 1.000000 s, not (force, torque) of 3 numbers each",
        }
        for kind, value in returns.items():
            with self.subTest(kind):
                class Bad(PD):
                    def compute(self, s):
                        return value if s.time >= 1.0 else super().compute(s)

                with self.assertRaises(ct.ControllerError) as raised:
                    ct.simulate(ct.load_scenario(PAPER_2), controller=Bad)
                self.assertEqual((raised.exception.robot, raised.exception.time), (0, 1.0))
                self.assertIsNone(raised.exception.__cause__)
                self.assertEqual(str(raised.exception), f"{PAPER_2}: controller (python {__name__}.{Bad.__qualname__})"
                                 f": robot 0: python law {__name__}.{Bad.__qualname__}: {messages[kind]}")

    def test_a_torque_from_a_robot_that_only_pushes_is_the_laws_error(self):
        # paper-2's robots only push: the engine refuses robot 2's torque at
        # t = 1 s as it refuses a plug-in's, and the error is the law's.
        class Twists(PD):
            def __init__(self, params):
                super().__init__(params)
                self.robot = Twists.made = getattr(Twists, "made", -1) + 1

            def compute(self, s):
                force, _ = super().compute(s)
                return force, (0.0, 0.0, 0.5 if self.robot == 2 and s.time >= 1.0 else 0.0)

        with self.assertRaises(ct.ControllerError) as raised:
            ct.simulate(ct.load_scenario(PAPER_2), controller=Twists)
        self.assertEqual((raised.exception.robot, raised.exception.time), (2, 1.0))
        self.assertIsNone(raised.exception.__cause__)
        self.assertEqual(str(raised.exception), f"{PAPER_2}: controller (python {__name__}.{Twists.__qualname__})"
                         ": robot 2: returned a torque of [0.000000, 0.000000, 0.500000] N·m at t = 1.000000 s, "
                         "but robot.actuation is \"force\": this robot only pushes")

    def test_a_law_whose_constructor_raises_names_the_robot(self):
        class Refuses:
            def __init__(self, params):
                raise KeyError("gain")

        with self.assertRaises(ct.ControllerError) as raised:
            ct.simulate(ct.load_scenario(PAPER_2), controller=Refuses)
        self.assertIsInstance(raised.exception.__cause__, KeyError)
        self.assertEqual((raised.exception.robot, raised.exception.time), (0, None))
        self.assertIn("robot 0: python law", str(raised.exception))


class Campaigns(TempDir):
    def make_plan(self):
        base = json.loads(PAPER_2.read_text())
        base["simulation"]["duration"] = 20
        (self.dir / "base.json").write_text(json.dumps(base))
        plan = {"format": "cotransport.campaign/1", "name": "two-cells", "scenario": "base.json", "seed": 3,
                "trials": 3, "grid": {"controller.kp": [0.5, 1.0]},
                "random": {"payload.mass": {"uniform": [15, 25]}}}
        (self.dir / "plan.json").write_text(json.dumps(plan))
        return self.dir / "plan.json"

    def test_campaign_results_as_a_typed_frame(self):
        plan = self.make_plan()
        ct.campaign(plan, out=self.dir / "py", jobs=2)
        cli("campaign", plan, "--out", self.dir / "cli", "--jobs", "1", "--quiet")
        py_files = sorted(p.relative_to(self.dir / "py") for p in (self.dir / "py").rglob("*") if p.is_file())
        cli_files = sorted(p.relative_to(self.dir / "cli") for p in (self.dir / "cli").rglob("*") if p.is_file())
        self.assertEqual(py_files, cli_files)
        for name in py_files:
            self.assertEqual((self.dir / "py" / name).read_bytes(), (self.dir / "cli" / name).read_bytes(), name)
        df = ct.read_results(self.dir / "py")
        self.assertEqual(len(df), 6)
        self.assertEqual(list(df["cell"]), [0, 0, 0, 1, 1, 1])
        for column in ("cell", "trial", "N", "settled", "controller.kp", "payload.mass", "final_error_norm",
                       "predicted_error_norm", "max_peak_grip_force"):
            self.assertTrue(np.issubdtype(df[column].dtype, np.number), column)
        self.assertTrue(all(isinstance(w, list) for w in df["warnings"]))
        summary = ct.read_summary(self.dir / "py")
        for cell in summary["cells"]:
            rows = df[df["cell"] == cell["cell"]]
            for column, stats in cell["stats"].items():
                if stats["count"]:
                    self.assertAlmostEqual(rows[column].mean(), stats["mean"], delta=1e-12 * abs(stats["mean"]),
                                           msg=column)

    def test_read_results_takes_a_failure_column(self):
        folder = self.dir / "folder"
        folder.mkdir()
        (folder / "results.csv").write_text(
            "cell,trial,N,final_error_norm,warnings,outcome,failure\n"
            "0,0,4,0.5,slow_to_settle;not_settled,,\n"
            "0,1,4,,,,\"python law raised\"\n")
        df = ct.read_results(folder)
        self.assertEqual(list(df["failure"]), ["", "python law raised"])
        self.assertEqual(list(df["warnings"]), [["slow_to_settle", "not_settled"], []])
        self.assertTrue(np.issubdtype(df["final_error_norm"].dtype, np.floating))
        self.assertTrue(np.isnan(df["final_error_norm"][1]))
        self.assertEqual(df["N"].dtype, np.int64)

    def test_a_bad_plan_raises_the_cli_message(self):
        plan = self.dir / "plan.json"
        plan.write_text(json.dumps({"format": "cotransport.campaign/1"}))
        result = cli("campaign", plan, "--out", self.dir / "cli", check=False)
        with self.assertRaises(ct.ScenarioError) as raised:
            ct.campaign(plan, out=self.dir / "py")
        self.assertEqual("error: " + str(raised.exception) + "\n", result.stderr)
        self.assertFalse((self.dir / "py").exists())


if __name__ == "__main__":
    unittest.main()
