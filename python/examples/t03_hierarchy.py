#!/usr/bin/python3
"""Tutorial 3 in Python, a hierarchy: examples/t03_hierarchy.cpp with only
the language changed, printing the same numbers. A pair that depends on
other pairs and decides with their confidences.

It shows how to:
  * register a pair with dependencies (SimpleInverseModel.make with a list
    of pair names); the Core runs it after them in every step,
  * read the dependencies' confidences, as this step's evaluation left
    them, from the dict its inverse model receives,
  * give one pair a confidence function of its own (PairOptions).

Two low-level pairs explain the hand's motion as a reach for the cup
(x = -1) or for the keys (x = 2). The high-level pair follow_leader predicts
the hand as the low-level pair that leads would, so its own confidence says
how well "follow whoever leads" explains the motion.

         State {hand}
           |
     +-----+--------------+
     v                    v
  reach_cup (-1)      reach_keys (2)          level 0
     |                    |
     +--confidences-------+
               v
         follow_leader                        level 1

Run:  PYTHONPATH=build/python /usr/bin/python3 python/examples/t03_hierarchy.py
The output to expect ends the file; the ctest test example_t03_hierarchy_python
checks it.
"""

from hammer import Core, PairOptions, Signals, SimpleForwardModel, SimpleInverseModel, State

CUP = -1.0
KEYS = 2.0


def move_hand(name):
    def forward(command):
        following = State.make()
        following.put("hand", command.get("hand") + command.get("velocity"))
        return following

    return SimpleForwardModel.make(name, forward)


def register_reach(core, name, object_x):
    def inverse(current, target):
        hand = current.get("hand")
        command = Signals.make()
        command.put("hand", hand)
        command.put("velocity", 0.3 * (object_x - hand))
        return command

    core.registerPair(SimpleInverseModel.make(name, ["hand"], inverse), move_hand(name))


def closeness(pair, actual, predicted):
    return 1.0 - abs(actual.get("hand") - predicted.get("hand"))


def main():
    core = Core.make()
    register_reach(core, "reach_cup", CUP)
    register_reach(core, "reach_keys", KEYS)
    core.setConfidenceFunction(closeness)

    # The high-level pair: it moves the hand as the leading reach would.
    def follow(current, target, children):
        goal = KEYS if children["reach_keys"] > children["reach_cup"] else CUP
        hand = current.get("hand")
        command = Signals.make()
        command.put("hand", hand)
        command.put("velocity", 0.3 * (goal - hand))
        return command

    core.registerPair(SimpleInverseModel.make("follow_leader", ["hand"], ["reach_cup", "reach_keys"], follow),
                      move_hand("follow_leader"), PairOptions(confidence=closeness))

    print("levels: %d" % core.levels())
    print("step  hand   reach_cup  reach_keys  follow_leader  leader")
    hand = 0.0
    for t in range(9):
        observation = State.make()
        observation.put("hand", hand)
        core.step(observation)
        if t > 0:
            c = core.confidences()
            print("%4d  %.3f  %9.3f  %10.3f  %13.3f  %s" %
                  (t, hand, c["reach_cup"], c["reach_keys"], c["follow_leader"],
                   "reach_keys" if c["reach_keys"] > c["reach_cup"] else "reach_cup"))
        # The hand goes first a little towards the cup, then to the keys.
        hand += 0.3 * (CUP - hand) if t < 2 else 0.3 * (KEYS - hand)


if __name__ == "__main__":
    main()

"""Expected output:
levels: 2
step  hand   reach_cup  reach_keys  follow_leader  leader
   1  -0.300      1.000       0.100          1.000  reach_cup
   2  -0.510      2.000       0.200          2.000  reach_cup
   3  0.243      2.100       1.200          2.100  reach_cup
   4  0.770      2.200       2.200          2.200  reach_cup
   5  1.139      2.300       3.200          2.300  reach_keys
   6  1.397      2.400       4.200          3.300  reach_keys
   7  1.578      2.500       5.200          4.300  reach_keys
   8  1.705      2.600       6.200          5.300  reach_keys
"""
