"""armature: rigid parts, joints and kinematic trees from 2D feature-point trajectories.

Settings are keyword arguments by the same names as the command line's flags, without dashes
(eps_r=10, motion_groups=False, paper settings via paper=True); positions are pixels, tracks an
array of shape (frames, points, 2).

    import armature
    tracks, visible, ids, truth = armature.synth(scene="human", sigma=0.5, elastic=1, seed=3)
    model = armature.extract(tracks, visible)
    model["labels"]           # part id per point, -1 for none
    model["parts"][0]["pose"] # (frames, 3): origin x, y and angle of part 0's frame
    model["joints"][0]["track"], model["tree"]
    armature.score(truth, model)["joints"]["recall"]

Models and truths are dicts of numpy arrays, the same whether made here or read from a file
(read_model, read_truth); their "json" is the file's text, which write_model and write_truth
write.
"""
import json
import os

from . import _armature

Error = _armature.Error

__all__ = ["Error", "extract", "synth", "score", "read_trajectories", "write_trajectories",
           "read_model", "write_model", "read_truth", "write_truth", "paper_settings"]


def paper_settings():
    """The settings of the paper's method (extract --paper), as a dict."""
    return json.loads(_armature.paper_settings())


def _settings(settings):
    """Keyword settings as the settings tables' JSON; paper=True starts from the paper's."""
    if settings.pop("paper", False):
        settings = {**paper_settings(), **settings}
    return json.dumps(settings)


def extract(tracks, visible=None, ids=None, groups=0, **settings):
    """The model of tracks (frames, points, 2) with visible (frames, points) booleans or None.

    Returns a dict: ids and labels (points,), parts [{id, object, points, pose (frames, 3),
    seen}], joints [{parts, inaccuracy, local (2, 2), track (frames, 2), seen}], tree (joints, 2)
    of [parent, child], noise (stage 5b's scale, px) and json (the model JSON text); seen is
    (intervals, 2): the [first, last] frames in which it was seen."""
    return _armature.extract(tracks, visible, ids, _settings(settings), int(groups))


def synth(**settings):
    """A simulated sequence: (tracks, visible, ids, truth), truth as read_truth gives it."""
    (tracks, visible, ids), truth = _armature.synth(json.dumps(settings))
    return tracks, visible, ids, truth


def _json_text(value, name):
    """A model's or truth's JSON text: its dict's "json", a JSON dict, JSON text or a path."""
    if isinstance(value, dict):
        return value["json"] if "json" in value else json.dumps(value)
    if isinstance(value, str) and value.lstrip().startswith("{"):
        return value
    try:
        with open(value) as f:
            return f.read()
    except OSError as e:
        raise Error(f"{name}: cannot read {value}: {e.strerror}") from None


def score(truth, model):
    """Metrics of model against truth, as `armature score` gives them. Each is a dict made here
    or read (read_model, read_truth), a JSON dict, JSON text or a path to a JSON file."""
    return json.loads(_armature.score(_json_text(truth, "truth"), _json_text(model, "model")))


def read_trajectories(path):
    """(tracks (frames, points, 2), visible (frames, points), ids (points,)) of a CSV or .mat."""
    return _armature.read_trajectories(str(path))


def write_trajectories(path, tracks, visible=None, ids=None):
    """Writes the CSV every command reads (rows only where visible)."""
    _armature.write_trajectories(str(path), tracks, visible, ids)


def read_model(path, tracks=None, visible=None, ids=None):
    """A model JSON, checked as `armature score` checks it, as the dict extract returns. With
    the tracks it was made from, labels follow their points and each part has its pose;
    without, ids are the points the model names and poses are None."""
    return _armature.read_model(str(path), tracks, visible, ids)


def write_model(path, model):
    """Writes the model JSON of extract's (or read_model's) dict, as extract --no-timings does."""
    _write_text(path, model["json"])


def read_truth(path):
    """A truth JSON (the simulator's, or a user's points[{id, part}]) or a Hopkins .mat's motion
    groups, as a dict: frames, ids, labels, objects and kinds per point, parts [{id, object,
    parent, name, background, pose (frames, 3) or None}], joints [{parts, track (frames, 2)}]
    and tree (joints, 2), both None when the truth says nothing of joints, and json."""
    return _armature.read_truth(str(path))


def write_truth(path, truth):
    """Writes the truth JSON of read_truth's (or synth's) dict, as synth does."""
    _write_text(path, truth["json"])


def _write_text(path, text):
    """Whole or not at all, as the tools write: a temporary file beside it, then renamed."""
    path = os.fspath(path)
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp")
    try:
        with open(tmp, "w") as f:
            f.write(text + "\n")
        os.replace(tmp, path)
    except OSError as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise Error(f"{path}: cannot write: {e.strerror}") from None
