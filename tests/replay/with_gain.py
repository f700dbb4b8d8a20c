#!/usr/bin/python3
"""Writes a copy of a scenario that names a robot file, with one gain changed: gains.k of the
robot file with k[INDEX] = VALUE, the robot path made absolute (the copy lives elsewhere).

  with_gain.py SCENARIO OUT INDEX VALUE
"""
import json
import os
import sys

src, out, index, value = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
with open(src) as f:
    sc = json.load(f)
robot = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(src)), sc["robot"]))
with open(robot) as f:
    k = json.load(f)["gains"]["k"]
k[index] = value
sc["robot"] = robot
sc["gains"] = {"k": k}
with open(out, "w") as f:
    json.dump(sc, f, indent=2)
print("with_gain: %s: k%d = %g" % (out, index + 1, value))
