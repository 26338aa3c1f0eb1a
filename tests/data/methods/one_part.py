"""A method for the sweep tests: every point in one part, no joints (armature's model JSON)."""
import json
import sys

tracks, model = sys.argv[1], sys.argv[2]
frames, points = set(), set()
with open(tracks) as f:
    next(f)  # frame,point,x,y
    for line in f:
        if line.strip():
            frame, point = line.split(",")[:2]
            frames.add(int(frame))
            points.add(int(point))
with open(model, "w") as f:
    json.dump({"frames": len(frames), "points": len(points), "objects": 1,
               "parts": [{"id": 0, "object": 0, "points": sorted(points), "triangles": []}],
               "joints": [], "tree": [], "unassigned": []}, f)
