"""Tests of the Python package (run by tests/python/run.sh inside a fresh virtual
environment where `pip install ./python` installed it). CAGECAST_CLI is the cagecast
command, CAGECAST_DATA the data/makehuman folder."""

import os
import re
import subprocess
import sys
import tempfile
import threading
import unittest
from pathlib import Path

import numpy as np

import cagecast
from cagecast.files import read_obj, read_skeleton_json

CLI = os.environ["CAGECAST_CLI"]
DATA = Path(os.environ["CAGECAST_DATA"])
END_JOINTS = ["hand_l", "hand_r", "foot_l", "foot_r", "head"]


def character(name):
    polygons = read_obj(DATA / f"{name}.obj")
    rig = read_skeleton_json(DATA / f"{name}.skeleton.json")
    return (cagecast.Mesh(polygons.positions, polygons.face_counts, polygons.face_indices),
            cagecast.Skeleton(rig.positions, rig.parents, rig.names))


def character_args(side, name):
    return [f"--{side}-skin", DATA / f"{name}.obj", f"--{side}-skeleton",
            DATA / f"{name}.skeleton.json"]


def run(*command):
    subprocess.run([str(c) for c in command], check=True, stdout=subprocess.DEVNULL)


class Version(unittest.TestCase):
    def test_version_is_the_librarys(self):
        cargo = (Path(__file__).resolve().parents[2] / "Cargo.toml").read_text()
        self.assertIn(f'version = "{cagecast.version()}"', cargo)
        self.assertEqual(cagecast.__version__, cagecast.version())


class ReadmeExample(unittest.TestCase):
    def test_readme_python_example_runs_as_printed(self):
        root = Path(__file__).resolve().parents[2]
        readme = (root / "README.md").read_text(encoding="utf-8")
        section = readme[readme.index("## Python"):]
        code = section[section.index("```python") + len("```python"):]
        code = code[:code.index("```")]
        result = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True,
                                text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertRegex(result.stdout.strip(), r"^\(\d+, 3\) \(\d+, 3\)$")


class AgainstTheCommandLine(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = Path(tempfile.mkdtemp())
        cls.skin, cls.rig = character("template")

    def test_cage_equals_the_cli_cage(self):
        cage = cagecast.Cage.build(self.skin, self.rig, END_JOINTS,
                                   cagecast.CageOptions.with_density(8, 8, 4))
        cage.repair(self.skin)
        run(CLI, "cage", "--skin", DATA / "template.obj", "--skeleton",
            DATA / "template.skeleton.json", "--end-joints", ",".join(END_JOINTS),
            "--density", "8,8,4", "--repair", "-o", self.folder / "cage.obj")
        expected = read_obj(self.folder / "cage.obj")
        np.testing.assert_array_equal(cage.triangles.reshape(-1), expected.face_indices)
        self.assertLessEqual(np.abs(cage.positions - expected.positions).max(), 1e-12)

    def test_module_prints_the_clis_repair_outcome(self):
        def repair_lines(*command):
            out = subprocess.run([str(c) for c in command], check=True, capture_output=True,
                                 text=True).stdout
            return [re.sub(r" in [0-9.]+ s", " in T s", line) for line in out.splitlines()
                    if line.startswith("repair")]
        cage = ["cage", "--skin", DATA / "template.obj", "--skeleton",
                DATA / "template.skeleton.json", "--end-joints", ",".join(END_JOINTS),
                "--density", "8,4,2", "--repair"]
        retarget = ["retarget", *character_args("template", "template"),
                    *character_args("target", "fat"), "--end-joints", ",".join(END_JOINTS),
                    "--density", "8,4,2", "--repair"]
        for which, arguments, out in [("cage", cage, ["-o", self.folder / "outcome.obj"]),
                                      ("retarget", retarget, ["-o", self.folder / "outcome"])]:
            cli = repair_lines(CLI, *arguments, *out)
            self.assertEqual(len(cli), 1 if which == "cage" else 2, cli)
            self.assertEqual(cli, repair_lines(sys.executable, "-m", "cagecast", *arguments, *out))

    def test_module_retarget_equals_the_cli_byte_for_byte(self):
        arguments = [*character_args("template", "template"), *character_args("target", "fat"),
                     "--end-joints", ",".join(END_JOINTS), "--density", "8,8,4", "--repair",
                     "--embed", DATA / "template_muscles.obj"]
        run(CLI, "retarget", *arguments, "-o", self.folder / "cli")
        run(sys.executable, "-m", "cagecast", "retarget", *arguments, "-o", self.folder / "py")
        written = sorted(p.name for p in (self.folder / "cli").iterdir())
        self.assertEqual(written, sorted(p.name for p in (self.folder / "py").iterdir()))
        for name in written:
            self.assertEqual((self.folder / "cli" / name).read_bytes(),
                             (self.folder / "py" / name).read_bytes(), name)


class Errors(unittest.TestCase):
    def test_open_mesh_raises_with_status_and_element(self):
        positions = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
        with self.assertRaises(cagecast.CagecastError) as caught:
            cagecast.Mesh(positions, [3, 3, 3], [0, 2, 1, 0, 1, 3, 1, 2, 3])
        self.assertEqual(caught.exception.status_name, "CAGECAST_OPEN_SURFACE")
        self.assertIn("edge", caught.exception.message)

    def test_wrong_shape_is_a_value_error(self):
        with self.assertRaises(ValueError):
            cagecast.Mesh(np.zeros((4, 2)), [3], [0, 1, 2])

    def test_auto_end_joints_are_wrists_ankles_and_head(self):
        _, rig = character("template")
        self.assertEqual(sorted(rig.auto_end_joints()), sorted(END_JOINTS))

    def test_unknown_end_joint_names_it(self):
        skin, rig = character("template")
        with self.assertRaises(cagecast.CagecastError) as caught:
            cagecast.Cage.build(skin, rig, ["hand_l", "wrist_nowhere"])
        self.assertIn("wrist_nowhere", str(caught.exception))


class ProgressAndCancel(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.skin, cls.rig = character("template")

    def test_false_cancels_with_cancelled_error(self):
        with self.assertRaises(cagecast.CancelledError) as caught:
            cagecast.Cage.build(self.skin, self.rig, END_JOINTS, progress=lambda s, f: False)
        self.assertEqual(caught.exception.status_name, "CAGECAST_CANCELLED")

    def test_exception_in_callback_cancels_and_is_raised(self):
        class Stop(Exception):
            pass

        def callback(stage, fraction):
            raise Stop(stage)

        with self.assertRaises(Stop):
            cagecast.Cage.build(self.skin, self.rig, END_JOINTS, progress=callback)

    def test_cancelled_repair_leaves_the_cage_unchanged(self):
        cage = cagecast.Cage.build(self.skin, self.rig, END_JOINTS)
        before = cage.positions
        with self.assertRaises(cagecast.CancelledError):
            cage.repair(self.skin, progress=lambda stage, fraction: fraction < 0.2)
        np.testing.assert_array_equal(cage.positions, before)

    def test_progress_reports_fractions(self):
        seen = []
        cagecast.Cage.build(self.skin, self.rig, END_JOINTS,
                            progress=lambda stage, fraction: seen.append((stage, fraction)))
        self.assertTrue(seen)
        self.assertTrue(all(0.0 <= f <= 1.0 for _, f in seen))


class Threads(unittest.TestCase):
    def test_two_threads_build_at_once_and_python_runs_meanwhile(self):
        skin, rig = character("template")
        reference = cagecast.Cage.build(skin, rig, END_JOINTS).positions
        results, ticks = [None, None], [0]

        def build(slot):
            results[slot] = cagecast.Cage.build(skin, rig, END_JOINTS).positions

        threads = [threading.Thread(target=build, args=(i,)) for i in range(2)]
        for thread in threads:
            thread.start()
        while any(t.is_alive() for t in threads):
            ticks[0] += 1  # runs only while the library has released the GIL
        for thread in threads:
            thread.join()
        for positions in results:
            np.testing.assert_array_equal(positions, reference)
        self.assertGreater(ticks[0], 1000)

    def test_a_thread_with_its_own_worker_builds_the_same_cage(self):
        skin, rig = character("template")
        reference = cagecast.Cage.build(skin, rig, END_JOINTS).positions
        seen = {}

        def build():
            cagecast.set_worker_threads(1)
            seen["setting"] = cagecast.worker_threads()
            seen["positions"] = cagecast.Cage.build(skin, rig, END_JOINTS).positions
            with self.assertRaises(cagecast.CagecastError) as caught:
                cagecast.set_worker_threads(5000)
            seen["status"] = caught.exception.status_name

        thread = threading.Thread(target=build)
        thread.start()
        thread.join()
        self.assertEqual(seen["setting"], 1)
        np.testing.assert_array_equal(seen["positions"], reference)
        self.assertEqual(seen["status"], "CAGECAST_INVALID_ARGUMENT")
        self.assertEqual(cagecast.worker_threads(), 0, "the setting is the thread's own")


class Bindings(unittest.TestCase):
    def test_binding_deform_equals_map_points(self):
        skin, rig = character("template")
        target_skin, target_rig = character("fat")
        cage = cagecast.Cage.build(skin, rig, END_JOINTS)
        target = cagecast.Cage.build(target_skin, target_rig, END_JOINTS)
        points = skin.positions[::50]
        binding = cagecast.Binding(cage, points)
        np.testing.assert_array_equal(binding.deform(target),
                                      cagecast.map_points(cage, target, points))
        np.testing.assert_array_equal(binding.deform(target.positions), binding.deform(target))
        self.assertEqual(binding.point_count, len(points))


if __name__ == "__main__":
    unittest.main()
