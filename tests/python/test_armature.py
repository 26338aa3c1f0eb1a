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
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")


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
        # Found from the tracks seen in every frame, each part and joint is seen throughout.
        for item in model["parts"] + model["joints"]:
            np.testing.assert_array_equal(item["seen"], [[0, self.tracks.shape[0] - 1]])

    def test_tracks_that_end_give_the_tools_model_and_poses_where_seen(self):
        d = os.path.join(self.d, "life")
        cli("synth", "--scene", "chain", "--frames", "120", "--sigma", "0.5", "--seed", "2", "--life", "60", "-o", d)
        tracks, visible, ids = armature.read_trajectories(os.path.join(d, "tracks.csv"))
        self.assertLess(visible.all(axis=0).mean(), 0.2)  # few tracks last every frame
        model = armature.extract(tracks, visible, ids)
        path = os.path.join(d, "model.json")
        cli("extract", os.path.join(d, "tracks.csv"), "--no-timings", "-o", path)
        with open(path) as f:
            self.assertEqual(json.loads(model["json"]), json.load(f))
        self.assertIsNotNone(model["block"])
        self.assertGreater(len(model["joints"]), 0)
        poses = {p["id"]: p["pose"] for p in model["parts"]}
        for joint in model["joints"]:
            seen = np.zeros(tracks.shape[0], bool)
            for first, last in joint["seen"]:
                seen[first:last + 1] = True
            self.assertEqual(np.isfinite(joint["track"]).all(axis=1).tolist(), seen.tolist())
            for side in (0, 1):
                pose = poses[joint["parts"][side]][seen]
                c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
                local = joint["local"][side]
                world = pose[:, :2] + np.stack([c * local[0] - s * local[1], s * local[0] + c * local[1]], axis=1)
                # Within mu and the gap between extract()'s frames and frame_part's.
                gap = np.linalg.norm(world - joint["track"][seen], axis=1)
                self.assertLessEqual(gap.max(), joint["inaccuracy"] / 2 + 0.5)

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
        # The truth made here is the truth read from the tool's file, and writes that file.
        read = armature.read_truth(os.path.join(d, "truth.json"))
        self.assertEqual(truth["json"], read["json"])
        np.testing.assert_array_equal(truth["labels"], read["labels"])
        out = os.path.join(self.d, "truth_again.json")
        armature.write_truth(out, truth)
        with open(out) as a, open(os.path.join(d, "truth.json")) as b:
            self.assertEqual(a.read(), b.read())

    def test_truth_as_arrays(self):
        truth = armature.read_truth(os.path.join(self.d, "truth.json"))
        with open(os.path.join(self.d, "truth.json")) as f:
            raw = json.load(f)
        np.testing.assert_array_equal(truth["ids"], [p["id"] for p in raw["points"]])
        np.testing.assert_array_equal(truth["labels"], [p["part"] for p in raw["points"]])
        self.assertEqual(truth["kinds"], [p["kind"] for p in raw["points"]])
        self.assertEqual(len(truth["joints"]), len(raw["joints"]))
        np.testing.assert_array_equal(truth["joints"][0]["track"], raw["joints"][0]["track"])
        np.testing.assert_array_equal(truth["tree"], raw["tree"])
        self.assertEqual(truth["parts"][1]["pose"].shape, (120, 3))
        # A user's labels and a Hopkins .mat say nothing of joints: None, and score does not
        # score them, as the tool does not.
        mine = os.path.join(self.d, "mine.json")
        with open(mine, "w") as f:
            json.dump({"points": [{"id": p["id"], "part": p["part"]} for p in raw["points"]]}, f)
        labels = armature.read_truth(mine)
        self.assertIsNone(labels["joints"])
        self.assertIsNone(labels["tree"])
        np.testing.assert_array_equal(labels["labels"], truth["labels"])
        model = armature.extract(self.tracks, self.visible, self.ids)
        self.assertEqual(armature.score(labels, model), armature.score(mine, model))
        self.assertIsNone(armature.score(labels, model)["joints"]["precision"])
        mat = os.path.join(DATA, "hopkins155", "arm", "arm_truth.mat")
        arm = armature.read_truth(mat)
        self.assertIsNone(arm["joints"])
        self.assertEqual(set(arm["labels"].tolist()), {0, 1})
        tracks, visible, ids = armature.read_trajectories(mat)
        np.testing.assert_array_equal(arm["ids"], ids)
        arm_model = armature.extract(tracks, visible, ids)
        path = os.path.join(self.d, "arm_model.json")
        armature.write_model(path, arm_model)
        self.assertEqual(armature.score(arm, arm_model), json.loads(cli("score", mat, path)))

    def test_model_read_back_is_the_model_made(self):
        model = armature.extract(self.tracks, self.visible, self.ids)
        path = os.path.join(self.d, "written.json")
        armature.write_model(path, model)
        tool = os.path.join(self.d, "tool.json")
        cli("extract", os.path.join(self.d, "tracks.csv"), "--no-timings", "-o", tool)
        with open(path) as a, open(tool) as b:
            self.assertEqual(a.read(), b.read())
        for read in (armature.read_model(tool, self.tracks, self.visible, self.ids), armature.read_model(tool)):
            np.testing.assert_array_equal(read["ids"], model["ids"])
            np.testing.assert_array_equal(read["labels"], model["labels"])
            np.testing.assert_array_equal(read["tree"], model["tree"])
            self.assertEqual(read["json"], model["json"])
            for a, b in zip(read["joints"], model["joints"]):
                np.testing.assert_array_equal(a["track"], b["track"])
                np.testing.assert_array_equal(a["local"], b["local"])
        with_tracks = armature.read_model(tool, self.tracks, self.visible, self.ids)
        for a, b in zip(with_tracks["parts"], model["parts"]):
            np.testing.assert_array_equal(a["pose"], b["pose"])
        self.assertIsNone(armature.read_model(tool)["parts"][0]["pose"])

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
        bad_model = os.path.join(self.d, "bad_model.json")
        with open(bad_model, "w") as f:
            f.write('{"frames": 120, "points": 3, "objects": 1, "parts": [{"id": 0, "object": 0}]}')
        with self.assertRaisesRegex(armature.Error, r"bad_model.json: parts\[0\]: missing field \"points\""):
            armature.read_model(bad_model)
        model = os.path.join(self.d, "short.json")
        cli("synth", "--scene", "chain", "--frames", "30", "--seed", "2", "-o", os.path.join(self.d, "short"))
        cli("extract", os.path.join(self.d, "short", "tracks.csv"), "-o", model)
        with self.assertRaisesRegex(armature.Error, "short.json: a model of .* frames does not fit tracks"):
            armature.read_model(model, self.tracks, self.visible, self.ids)
        with self.assertRaisesRegex(armature.Error, "no_such.json"):
            armature.read_truth(os.path.join(self.d, "no_such.json"))
        with self.assertRaisesRegex(armature.Error, "cannot write"):
            armature.write_model(os.path.join(self.d, "no", "such", "folder.json"), {"json": "{}"})


if __name__ == "__main__":
    unittest.main()
