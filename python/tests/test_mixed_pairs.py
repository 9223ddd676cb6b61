"""A Python pair and C++ pairs in one Core, at 1 and 2 threads, give the
confidences of the C++ reference, step by step and bit for bit."""

import pytest

import hammer
from hammer import macarena, skeleton
from conftest import RECORDING

FRAMES = 300


class DelegatingInverse(hammer.InverseModel):
    """A Python inverse model computing what a C++ Nao pose model computes."""

    def __init__(self, name, arm, pose):
        super().__init__(name, macarena.armAspects(arm))
        self.inner = macarena.NaoPoseInverseModel(arm, pose)
        self.calls = 0

    def execute(self, current, target, dependencies):
        self.calls += 1
        commands = self.inner.compute(current, target)
        signals = hammer.Signals.make()
        for name in commands.names():  # rebuilt in Python, value by value
            signals.put(name, commands.get(name))
        return signals


class DelegatingForward(hammer.ForwardModel):
    def __init__(self, name, arm):
        super().__init__(name)
        self.inner = macarena.NaoArmForwardModel(arm)

    def execute(self, signals):
        prediction = self.inner.compute(signals)
        copy = hammer.State.make()
        for name in prediction.names():
            copy.put(name, prediction.get(name))
        return copy


def frames():
    states = []
    for frame in skeleton.openRecording(RECORDING):
        states.append(skeleton.armAngleState(frame))
        if len(states) == FRAMES:
            return states
    return states


def reference_confidences(states):
    core = hammer.Core.make(hammer.CoreOptions(threads=1))
    core.setConfidenceFunction(macarena.MacarenaConfidence())
    macarena.NaoRobot().registerPosePairs(core)
    history = []
    for s in states:
        core.step(s)
        history.append(core.confidences())
    return history


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("python_confidence", [False, True])
def test_python_and_cpp_pairs_in_one_core_match_the_cpp_reference(threads, python_confidence):
    states = frames()
    reference = reference_confidences(states)

    # inlineThreshold 0: every level is spread over the threads, so that the
    # Python pair really runs beside the C++ pairs at 2 threads.
    core = hammer.Core.make(hammer.CoreOptions(threads=threads, inlineThreshold=0.0))
    cpp = macarena.MacarenaConfidence()
    core.setConfidenceFunction(cpp)
    macarena.NaoRobot().registerPosePairs(core)
    inverse = DelegatingInverse("py_left_crossed", macarena.Arm.Left, macarena.Pose.Crossed)
    core.registerPair(inverse, DelegatingForward("py_left_crossed", macarena.Arm.Left))
    if python_confidence:
        core.setConfidenceFunction("py_left_crossed", lambda pair, actual, predicted: cpp(pair, actual, predicted))
    for t, s in enumerate(states):
        core.step(s)
        confidences = core.confidences()
        python_value = confidences.pop("py_left_crossed")
        assert confidences == reference[t], "step %d" % t
        assert python_value == reference[t]["left_crossed"], "step %d" % t
    assert inverse.calls == FRAMES and core.threads() == threads
    assert reference[-1]["left_crossed"] > 0  # the comparison is not between zeros
