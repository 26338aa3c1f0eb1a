"""A method for the sweep tests that exits 0 but writes a model without its parts."""
import sys

with open(sys.argv[2], "w") as f:
    f.write('{"frames": 60, "points": 3, "objects": 1}')
