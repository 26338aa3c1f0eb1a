"""The Python package against the library's own command line tool (ARMATURE_CLI): the same
model, the same score, the same files."""
import json
import os
import subprocess
import tempfile
import unittest

import numpy as np

import armature

CLI = os.environ["ARMATURE_CLI"]


def cli(*args):
    return subprocess.run([CLI, *args], check=True, capture_output=True, text=True).stdout


class Bindings(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory(prefix="armature_python_")
        cls.d = cls.dir.name
        cli("synth", "--scene", "human", "--frames", "120", "--sigma", "0.5", "--elastic", "1",
            "--seed", "3", "--dropout", "0.1", "-o", cls.d)
        cls.tracks, cls.visible, cls.ids = armature.read_trajectories(os.path.join(cls.d, "tracks.csv"))

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_reads_incomplete_tracks_as_arrays(self):
        self.assertEqual(self.tracks.shape, (120, self.ids.size, 2))
        self.assertEqual(self.visible.shape, (120, self.ids.size))
        self.assertFalse(self.visible.all())  # --dropout hid some
        self.assertTrue(np.isnan(self.tracks[~self.visible]).all())
        self.assertTrue(np.isfinite(self.tracks[self.visible]).all())

    def test_writes_what_it_reads_byte_for_byte(self):
        out = os.path.join(self.d, "again.csv")
        armature.write_trajectories(out, self.tracks, self.visible, self.ids)
        with open(out) as a, open(os.path.join(self.d, "tracks.csv")) as b:
            self.assertEqual(a.read(), b.read())

    def test_extract_is_the_tools_model(self):
        for settings, flags in (({}, []), ({"paper": True}, ["--paper"]),
                                ({"eps_r": 10, "motion_groups": False}, ["--eps-r", "10", "--no-motion-groups"])):
            model = armature.extract(self.tracks, self.visible, self.ids, **settings)
            path = os.path.join(self.d, "model.json")
            cli("extract", os.path.join(self.d, "tracks.csv"), "--no-timings", *flags, "-o", path)
            with open(path) as f:
                self.assertEqual(json.loads(model["json"]), json.load(f), settings)

    def test_labels_poses_and_joints_agree(self):
        model = armature.extract(self.tracks, self.visible, self.ids)
        self.assertGreater(len(model["joints"]), 0)
        for part in model["parts"]:
            self.assertTrue((model["labels"][np.searchsorted(self.ids, part["points"])] == part["id"]).all())
        poses = {p["id"]: p["pose"] for p in model["parts"]}
        for joint in model["joints"]:
            # Each part's pose carries its local position of the joint to the joint's track, within
            # the joint's inaccuracy mu (the largest distance of the two parts' estimates).
            for side in (0, 1):
                pose = poses[joint["parts"][side]]
                c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
                local = joint["local"][side]
                world = pose[:, :2] + np.stack([c * local[0] - s * local[1], s * local[0] + c * local[1]], axis=1)
                gap = np.linalg.norm(world - joint["track"], axis=1)
                self.assertLessEqual(gap.max(), joint["inaccuracy"] / 2 + 1e-6)
        self.assertEqual(model["tree"].shape[1], 2)

    def test_score_is_the_tools(self):
        model = armature.extract(self.tracks, self.visible, self.ids)
        path = os.path.join(self.d, "model.json")
        with open(path, "w") as f:
            f.write(model["json"])
        truth = os.path.join(self.d, "truth.json")
        self.assertEqual(armature.score(truth, model), json.loads(cli("score", truth, path)))

    def test_synth_is_the_tools(self):
        tracks, visible, ids, truth = armature.synth(scene="chain", frames=60, sigma=0.5, seed=2)
        d = os.path.join(self.d, "chain")
        cli("synth", "--scene", "chain", "--frames", "60", "--sigma", "0.5", "--seed", "2", "-o", d)
        t, v, i = armature.read_trajectories(os.path.join(d, "tracks.csv"))
        np.testing.assert_array_equal(tracks, t)
        with open(os.path.join(d, "truth.json")) as f:
            self.assertEqual(truth, json.load(f))

    def test_bad_input_raises_naming_it(self):
        with self.assertRaisesRegex(armature.Error, r"tracks: expected an array of shape \(frames, points, 2\)"):
            armature.extract(np.zeros((3, 4)))
        with self.assertRaisesRegex(armature.Error, r"eps_r: must be in \(0, inf\), got -1"):
            armature.extract(self.tracks, self.visible, eps_r=-1)
        with self.assertRaisesRegex(armature.Error, r"no_such_setting"):
            armature.extract(self.tracks, self.visible, no_such_setting=1)
        bad = self.tracks.copy()
        bad[0, 0, 0] = np.nan
        with self.assertRaisesRegex(armature.Error, "finite"):
            armature.extract(bad)
        with self.assertRaisesRegex(armature.Error, "visible: expected a boolean array of shape"):
            armature.extract(self.tracks, self.visible[:5])


if __name__ == "__main__":
    unittest.main()
