"""A method for the sweep tests that fails, as a user's method may."""
import sys

print("no luck with", sys.argv[1], file=sys.stderr)
sys.exit(3)
