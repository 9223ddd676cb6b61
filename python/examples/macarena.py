#!/usr/bin/python3
"""The Macarena example in Python: recognise the Macarena in a recorded
skeleton stream with the Nao's ten pose pairs and the dance FSM.

It shows how to: read a recording frame by frame, turn each frame into the
six-angle State, step a Core holding C++ pairs from Python, take each step's
decisions the dance model takes on the frames' timestamps (every 0.5 s the
most confident pair of each arm wins), and its detections. The dance model resets the pose pairs'
confidences after each decision itself (a ChildReset): the program only
reads.

Pair graph (as examples/nao_macarena.cpp):

    left_resting  left_extended  left_crossed  left_to_head  left_to_hip
    right_resting right_extended right_crossed right_to_head right_to_hip
           \\        \\        |         /          /
            +--------+-------+--------+----------+
                             |
                       macarena_dance   (FSM over (left pose, right pose))

Run:  PYTHONPATH=build/python /usr/bin/python3 python/examples/macarena.py
      [recording] [--threads N] [--interval SECONDS] [--python-confidence]

Expected output on the shipped (synthetic) recording, shortened:

    HAMMER Macarena from Python: Nao, 11 pairs in 2 levels, 1 thread(s)
      0  frames 0-14       resting    resting
      1  frames 15-29      resting    resting
      2  frames 30-44      resting    extended
    ...
    >>> Macarena #1 detected: frames 30-329, intervals 2-21
    ...
    1446 frames, 96 intervals, Macarena performances detected: 3
"""

import argparse
import math
import sys

import hammer
from hammer import macarena, skeleton

ELBOW_THRESHOLD = math.pi / 2  # theta of equation 2 for the elbows
OTHER_THRESHOLD = 0.6  # and for the other angles


def macarena_confidence(pair, actual, predicted):
    """Equations 1-4 of the paper written in Python (the C++ one is
    hammer.macarena.MacarenaConfidence): the change of a pair's confidence."""
    names = predicted.names()
    if not names:
        return 0.0
    total = 0.0
    for name in names:
        error = math.fmod(abs(actual.get(name) - predicted.get(name)), 2 * math.pi)  # (1)
        if error > math.pi:
            error = 2 * math.pi - error
        threshold = ELBOW_THRESHOLD if name.endswith("elbow") else OTHER_THRESHOLD
        total += 1.0 - min(error / threshold, 1.0)  # (2), a reward in [0, 1]
    return total / len(names)  # (3), added to the confidence by the Core (4)


def run(recording, threads=1, interval=0.5, python_confidence=False, out=None):
    """Runs the example; returns (decisions, detections). A decision is
    (index, first frame, last frame, left pose, right pose)."""
    core = hammer.Core.make(hammer.CoreOptions(threads=threads))
    core.setConfidenceFunction(macarena_confidence if python_confidence else macarena.MacarenaConfidence())
    robot = macarena.NaoRobot()
    robot.registerPosePairs(core)
    dance = macarena.DanceModel.registerWith(core, macarena.DanceOptions(interval=interval))
    if out:
        print("HAMMER Macarena from Python: %s, %d pairs in %d levels, %d thread(s)"
              % (robot.name(), core.pairCount(), core.levels(), core.threads()), file=out)
    decisions = []
    frames = 0
    reported = 0
    for frame in skeleton.openRecording(recording):
        state = skeleton.armAngleState(frame)
        state.put("time", frame.time)  # the dance model cuts its intervals on it
        core.step(state)
        frames += 1
        for d in dance.decisionsSince(len(decisions)):
            left, right = d.figure.left, d.figure.right
            decisions.append((d.index, d.firstFrame, d.lastFrame, left, right))
            if out:
                print("  %3d  frames %-10s %-10s %s" % (d.index, "%d-%d" % (d.firstFrame, d.lastFrame),
                                                       macarena.poseName(left), macarena.poseName(right)), file=out)
        detections = dance.detections()
        for d in detections[reported:]:
            if out:
                print("  >>> Macarena #%d detected: frames %d-%d, intervals %d-%d"
                      % (d.number, d.firstFrame, d.lastFrame, d.firstInterval, d.lastInterval), file=out)
        reported = len(detections)
    if out:
        print("%d frames, %d intervals, Macarena performances detected: %d"
              % (frames, len(decisions), dance.detectionCount()), file=out)
    return decisions, dance.detections()


def main(argv):
    parser = argparse.ArgumentParser(description="The Macarena example, from Python.")
    parser.add_argument("recording", nargs="?", default=macarena.defaultRecordingPath(),
                        help="skeleton recording (own CSV, MSRC-12 or PRECOG); default: the shipped one")
    parser.add_argument("--threads", type=int, default=1, help="threads of the Core (default 1)")
    parser.add_argument("--interval", type=float, default=0.5,
                        help="seconds of frame time per decision (default 0.5 = 15 frames at 30 Hz)")
    parser.add_argument("--python-confidence", action="store_true",
                        help="use the confidence function written in Python instead of the C++ one")
    args = parser.parse_args(argv)
    try:
        run(args.recording, args.threads, args.interval, args.python_confidence, out=sys.stdout)
    except hammer.Error as error:
        print("macarena.py: %s" % error, file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
