"""100,000 steps with Python models, a Python confidence function and Python
observers keep memory flat: no reference is leaked per step."""

import gc
import os
import sys

import hammer

STEPS = 100_000
WARMUP = 10_000


def resident_bytes():
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_many_steps_keep_memory_flat():
    payload = [0.25] * 16  # a list of floats through every step

    def inverse(current, target, dependencies):
        signals = hammer.Signals.make()
        signals.put("x", current.get("x"))
        signals.put("payload", current.get("payload"))
        return signals

    def forward(signals):
        prediction = hammer.State.make()
        prediction.put("x", signals.get("x"))
        prediction.put("payload", signals.get("payload"))
        return prediction

    def confidence(pair, actual, predicted):
        return 1.0 if actual.get("x") == predicted.get("x") else 0.0

    seen = [0]

    def observer(info):
        seen[0] = info.step

    core = hammer.Core.make(hammer.CoreOptions(threads=2))
    core.registerPair(hammer.SimpleInverseModel.make("p", ["x", "payload"], [], inverse),
                      hammer.SimpleForwardModel.make("p", forward))
    core.setConfidenceFunction(confidence)
    core.addStepObserver(observer)
    state = hammer.State.make()
    state.put("x", 1.0)
    state.put("payload", payload)

    def run(steps):
        for _ in range(steps):
            core.step(state)

    run(WARMUP)
    gc.collect()
    before = resident_bytes()
    references = [sys.getrefcount(o) for o in (inverse, forward, confidence, observer, state, payload)]
    objects = len(gc.get_objects())
    run(STEPS - WARMUP)
    gc.collect()
    growth = resident_bytes() - before

    assert seen[0] == STEPS - 1 and core.confidence("p") == STEPS - 1
    assert [sys.getrefcount(o) for o in (inverse, forward, confidence, observer, state, payload)] == references
    assert len(gc.get_objects()) - objects < 100
    # One leaked State or Signals per step would be several MB over 90,000 steps.
    assert growth < 1 << 20, "resident memory grew by %d bytes" % growth
