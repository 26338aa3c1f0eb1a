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
"""
import json

from . import _armature

Error = _armature.Error

__all__ = ["Error", "extract", "synth", "score", "read_trajectories", "write_trajectories",
           "read_model", "paper_settings"]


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

    Returns a dict: labels (points,), parts [{id, object, points, pose (frames, 3)}],
    joints [{parts, inaccuracy, local (2, 2), track (frames, 2)}], tree (joints, 2) of
    [parent, child], noise (stage 5b's scale, px) and json (the model JSON text)."""
    return _armature.extract(tracks, visible, ids, _settings(settings), int(groups))


def synth(**settings):
    """A simulated sequence: (tracks, visible, ids, truth) with truth the truth JSON as a dict."""
    (tracks, visible, ids), truth = _armature.synth(json.dumps(settings))
    return tracks, visible, ids, json.loads(truth)


def score(truth, model):
    """Metrics of model (extract's dict, or model JSON text) against truth (a dict as synth
    returns, truth JSON text, or a path to a truth JSON)."""
    if isinstance(truth, dict):
        truth = json.dumps(truth)
    elif not truth.lstrip().startswith("{"):
        with open(truth) as f:
            truth = f.read()
    if isinstance(model, dict):
        model = model["json"]
    return json.loads(_armature.score(truth, model))


def read_trajectories(path):
    """(tracks (frames, points, 2), visible (frames, points), ids (points,)) of a CSV or .mat."""
    return _armature.read_trajectories(str(path))


def write_trajectories(path, tracks, visible=None, ids=None):
    """Writes the CSV every command reads (rows only where visible)."""
    _armature.write_trajectories(str(path), tracks, visible, ids)


def read_model(path):
    """The model JSON as a dict."""
    with open(path) as f:
        return json.load(f)
