"""The Python module: one small evaluation of a reference task, its results' shape, with and
without NumPy, and the command line's own message for a broken task file. Run from the project's root with
gripper_eval on PYTHONPATH and GE_BINARY naming gripper-eval (ctest does both)."""
import os
import subprocess
import sys
import tempfile
import time
import unittest

import gripper_eval as ge

TASK = "data/tasks/table_cylinders.yaml"
GRIPPER = "data/grippers/c_flat.yaml"
OUTCOMES = {"success", "interference", "failure", "unstable"}


class EvaluateTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        start = time.monotonic()
        cls.r = ge.evaluate(task=TASK, gripper=GRIPPER, samples=30, seed=1, threads=1,
                            robustness=5)
        print(f"evaluate: {time.monotonic() - start:.1f} s", file=sys.stderr)

    def test_metrics(self):
        r = self.r
        self.assertEqual((r["task"], r["gripper"], r["seed"], r["samples"]),
                         ("table_cylinders", "c_flat", 1, 30))
        self.assertTrue(r["complete"])
        for key in ("S", "C", "W", "W20", "robustness", "alignment", "Q", "stress_index",
                    "volume_index"):
            self.assertIn(key, r)
        # Jaw c holds the middle cylinder from the top (README: S = 0.83 at N = 500).
        self.assertGreater(r["S"], 0.5)
        self.assertLessEqual(r["S"], 1)
        self.assertGreater(r["W"], 0)
        self.assertGreaterEqual(r["W20"], r["W"])
        self.assertEqual(r["stress_index"], 0)  # jaw c breaks under its force (README)
        self.assertEqual(r["Q"], 0)  # and a geometric mean follows it
        self.assertEqual(r["summary"]["indices"]["success"], r["S"])
        self.assertEqual(r["summary"]["perturbed"]["copies"], 5)
        self.assertGreaterEqual(r["robustness"], 0)

    def test_episodes(self):
        counts, episodes = self.r["counts"], self.r["episodes"]
        n = counts["filtered_targets"]
        self.assertGreater(n, 0)
        self.assertEqual(counts["episodes"], n)
        for column in episodes.values():
            self.assertEqual(len(column), n)
        self.assertLessEqual(set(episodes["outcome"]), OUTCOMES)
        outcomes = list(episodes["outcome"])
        self.assertEqual(outcomes.count("success"), counts["success"])
        self.assertEqual(outcomes.count("failure"), counts["failure"])

    def test_numpy_columns(self):
        import numpy as np
        episodes = self.r["episodes"]
        self.assertEqual(episodes["grasp_id"].dtype, np.int64)
        self.assertEqual(episodes["epsilon"].dtype, np.float64)
        won = episodes["outcome"] == "success"
        self.assertAlmostEqual(episodes["epsilon"][won].mean(), self.r["W"], places=12)


class InputErrorTest(unittest.TestCase):
    def test_value_error_with_the_command_lines_message(self):
        with tempfile.TemporaryDirectory() as d:
            task = os.path.join(d, "broken.yaml")
            with open(task, "w") as f:
                f.write(f"object: {os.path.abspath('data/objects/cylinder.yaml')}\n"
                        "approach: {direction: [0, 0, -1], cone_deg: 45}\n"
                        "sampling: {n: 0}\n")
            with self.assertRaises(ValueError) as raised:
                ge.evaluate(task=task, gripper=GRIPPER, samples=10)
            message = str(raised.exception)
            self.assertIn(task + ":3:", message)
            cli = subprocess.run([os.environ["GE_BINARY"], "evaluate", "--task", task,
                                  "--gripper", GRIPPER, "--out", os.path.join(d, "out")],
                                 capture_output=True, text=True)
            self.assertEqual(cli.returncode, 2)
            self.assertEqual(cli.stderr, f"error: {message}\n")

    def test_bad_arguments(self):
        with self.assertRaises(ValueError):
            ge.evaluate(task=TASK, gripper=GRIPPER, samples=0)
        with self.assertRaisesRegex(ValueError, "robustness.n"):
            ge.evaluate(task=TASK, gripper=GRIPPER, robustness=-1)
        with self.assertRaises(ValueError):
            ge.evaluate(task=TASK, gripper=GRIPPER, approach="sideways")


class WithoutNumpyTest(unittest.TestCase):
    def test_lists(self):
        saved = sys.modules.get("numpy")
        sys.modules["numpy"] = None  # import numpy now raises ImportError
        try:
            r = ge.evaluate(task=TASK, gripper=GRIPPER, samples=5, seed=1, threads=1,
                            robustness=0)
        finally:
            if saved is None:
                del sys.modules["numpy"]
            else:
                sys.modules["numpy"] = saved
        self.assertIsInstance(r["episodes"]["outcome"], list)
        self.assertEqual(len(r["episodes"]["epsilon"]), r["counts"]["filtered_targets"])
        self.assertIsNone(r["robustness"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
