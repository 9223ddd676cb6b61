#!/usr/bin/python3
"""Tutorial 5 in Python, learned gestures: examples/t05_learned_gestures.cpp
with only the language changed, printing the same lines. Pairs learned from
demonstrations, loaded from a model file, recognising a person frame by
frame.

It shows how to:
  * load the model file hammer-train writes (learned.readModelSet); a file
    that does not fit (unknown feature, bad number) raises hammer.ParseError
    naming its file, line and column, before any frame is seen,
  * run its gesture pairs against one person's skeletons
    (learned.GestureRecogniser: one inverse-forward pair per gesture and one
    for rest, each predicting the person's features from its learned phase
    states),
  * read the detections: which gesture, when, its score, and since when it
    had led every pair's score (how early it was seen coming).

The model file examples/data/raise_models.txt holds one gesture, "raise"
(the right arm swung up sideways), learned by hammer-train from the
synthetic demonstrations the C++ tutorial writes
(hammer_t05_learned_gestures --write-demonstrations FILE). The person this
program then watches is made up the same way but smaller (a stick figure of
0.95 the height) and slower: rest, three raises, rest.

  skeleton ──features──> pair "rest"  (null)     ──┐
                    ──> pair "raise" (learned)  ──┴──> posterior ──> detections

Run:  PYTHONPATH=build/python /usr/bin/python3 python/examples/t05_learned_gestures.py [MODEL_FILE]
The output to expect ends the file; the ctest test
example_t05_learned_gestures_python checks it.
"""

import math
import os
import sys

import hammer
from hammer import learned
from hammer.skeleton import Joint, Skeleton, Vector3

FRAME_PERIOD = 1.0 / 30
DEFAULT_MODELS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "data",
                              "raise_models.txt")


def stick_figure(time, scale, raise_):
    """A stick figure of height scale (1: about 1.75 m) facing the sensor
    2.5 m away; raise_ from 0 (right arm hanging) to 1 (right hand up)."""
    s = Skeleton()
    s.time = time

    def at(joint, x, y, z):
        s.set(joint, Vector3(x * scale, y * scale, 2.5 + z * scale))

    at(Joint.HipCenter, 0, 1.0, 0)
    at(Joint.Spine, 0, 1.15, 0)
    at(Joint.ShoulderCenter, 0, 1.4, 0)
    at(Joint.Head, 0, 1.6, 0)
    at(Joint.LeftShoulder, -0.2, 1.4, 0)
    at(Joint.LeftElbow, -0.22, 1.12, 0)
    at(Joint.LeftWrist, -0.23, 0.88, 0)
    at(Joint.LeftHand, -0.23, 0.8, 0)
    at(Joint.RightShoulder, 0.2, 1.4, 0)
    a = raise_ * 3.0  # radians from hanging, in the side plane
    at(Joint.RightElbow, 0.2 + 0.28 * math.sin(a), 1.4 - 0.28 * math.cos(a), 0)
    at(Joint.RightWrist, 0.2 + 0.52 * math.sin(a), 1.4 - 0.52 * math.cos(a), 0)
    at(Joint.RightHand, 0.2 + 0.6 * math.sin(a), 1.4 - 0.6 * math.cos(a), 0)
    at(Joint.LeftHip, -0.1, 1.0, 0)
    at(Joint.RightHip, 0.1, 1.0, 0)
    at(Joint.LeftKnee, -0.1, 0.55, 0)
    at(Joint.RightKnee, 0.1, 0.55, 0)
    at(Joint.LeftAnkle, -0.1, 0.1, 0)
    at(Joint.RightAnkle, 0.1, 0.1, 0)
    at(Joint.LeftFoot, -0.1, 0.05, -0.1)
    at(Joint.RightFoot, 0.1, 0.05, -0.1)
    return s


def main(argv):
    if len(argv) > 2 or (len(argv) == 2 and argv[1].startswith("-")):
        sys.stderr.write("usage: t05_learned_gestures.py [MODEL_FILE]\n")
        return 2
    path = argv[1] if len(argv) == 2 else DEFAULT_MODELS
    try:
        models = learned.readModelSet(path)
    except hammer.Error as e:
        # A ParseError says file:line:column: what in the file does not fit.
        sys.stderr.write("t05_learned_gestures.py: %s\n" % e)
        return 1
    print("%d gesture pair(s) and '%s', on %d feature(s)" % (len(models.gestures), models.null.name,
                                                             len(models.features)))
    for g in models.gestures:
        print("  %s: %d phase states, action point at phase %.2f" % (g.name, len(g.states), g.actionPhase))

    recogniser = learned.GestureRecogniser(models)
    t = 0.0
    frames = 0

    def watch(raise_):
        nonlocal t, frames
        if recogniser.step(stick_figure(t, 0.95, raise_)):
            for d in recogniser.detections():
                print("%6.3f s  detected %s (score %.2f, leading since %.3f s)" %
                      (d.time, models.gestures[d.gesture].name, d.score, d.leadingSince))
        t += FRAME_PERIOD
        frames += 1

    for _ in range(3):
        for f in range(15):
            watch(0.0)
        for f in range(30):
            watch(f / 29.0)
        for f in range(15):
            watch(1.0 - f / 14.0)
    for f in range(15):
        watch(0.0)
    print("%d frames watched" % frames)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

"""Expected output:
1 gesture pair(s) and 'rest', on 30 feature(s)
  raise: 7 phase states, action point at phase 0.47
 0.967 s  detected raise (score 1.00, leading since 0.567 s)
 2.967 s  detected raise (score 1.00, leading since 2.567 s)
 4.967 s  detected raise (score 1.00, leading since 4.567 s)
195 frames watched
"""
