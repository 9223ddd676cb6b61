"""The Macarena example run from Python gives exactly the decisions of the C++
example (runMacarena, what hammer_nao_macarena prints) on the shipped
synthetic recording."""

import io
import subprocess
import sys

import pytest

import hammer
from hammer import macarena
from conftest import RECORDING, SOURCE_DIR

import macarena as example  # python/examples/macarena.py


def cpp_reference(threads):
    options = macarena.MacarenaOptions()
    options.recording = RECORDING
    options.threads = threads
    options.printTimeline = False
    text = io.StringIO()
    result = macarena.runMacarena(options, macarena.NaoRobot(), text)
    assert "Macarena performances detected: 3 (the recording contains 3)" in text.getvalue()
    decisions = [(i.decision.index, i.decision.firstFrame, i.decision.lastFrame, i.decision.figure.left,
                  i.decision.figure.right) for i in result.intervals]
    return result, decisions


@pytest.mark.parametrize("threads", [1, 2])
@pytest.mark.parametrize("python_confidence", [False, True])
def test_python_macarena_gives_the_cpp_decisions(threads, python_confidence):
    result, reference = cpp_reference(threads)
    assert len(reference) == 96 and result.frames == 1446
    decisions, detections = example.run(RECORDING, threads=threads, python_confidence=python_confidence)
    assert decisions == reference
    assert [(d.firstFrame, d.lastFrame, d.firstInterval, d.lastInterval) for d in detections] == \
        [(d.firstFrame, d.lastFrame, d.firstInterval, d.lastInterval) for d in result.detections]
    assert len(detections) == 3


def test_python_confidence_equals_the_cpp_one_bit_for_bit():
    cpp = macarena.MacarenaConfidence()
    actual = hammer.State.make()
    predicted = hammer.State.make()
    for i, name in enumerate(macarena.armAspects(macarena.Arm.Left)):
        actual.put(name, 0.3 * i + 0.1)
        predicted.put(name, 2.9 - 0.7 * i)
    assert example.macarena_confidence("p", actual, predicted) == cpp("p", actual, predicted)
    assert cpp.threshold("left_elbow") == example.ELBOW_THRESHOLD
    assert macarena.MacarenaConfidence.angleError(0.0, 6.0) == pytest.approx(2 * 3.141592653589793 - 6.0)


def test_the_example_program_answers_help_and_runs():
    env_script = [sys.executable, f"{SOURCE_DIR}/python/examples/macarena.py"]
    help_run = subprocess.run(env_script + ["--help"], capture_output=True, text=True)
    assert help_run.returncode == 0 and "usage:" in help_run.stdout
    run = subprocess.run(env_script + [RECORDING, "--threads", "2"], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert run.stdout.rstrip().endswith("1446 frames, 96 intervals, Macarena performances detected: 3")
    bad = subprocess.run(env_script + ["/nonexistent.csv"], capture_output=True, text=True)
    assert bad.returncode == 1 and "cannot open" in bad.stderr


def test_a_malformed_recording_raises_parse_error_with_its_location(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("time,head_x,head_y,head_z\n0.0,1,2,3\n0.1,1,oops,3\n")
    with pytest.raises(hammer.ParseError) as info:
        for _ in hammer.skeleton.openRecording(str(path)):
            pass
    assert info.value.file == str(path) and info.value.line == 3 and info.value.column == 7
    assert info.value.reason == "not a number: 'oops'" and isinstance(info.value, hammer.Error)


def test_a_python_robot_runs_in_the_cpp_runner():
    class PythonNao(macarena.RobotPairs):
        """The Nao's pairs, each wrapped by a Python inverse model."""

        def name(self):
            return "PythonNao"

        def registerPosePairs(self, core):
            for arm in macarena.kArms:
                for pose in macarena.kPoses:
                    inner = macarena.NaoPoseInverseModel(arm, pose)
                    name = macarena.pairName(arm, pose)
                    inverse = hammer.SimpleInverseModel.make(
                        name, macarena.armAspects(arm),
                        lambda current, target, inner=inner: inner.compute(current, target))
                    core.registerPair(inverse, macarena.NaoArmForwardModel(arm))

    options = macarena.MacarenaOptions()
    options.recording = RECORDING
    options.printTimeline = False
    options.threads = 2
    result = macarena.runMacarena(options, PythonNao(), io.StringIO())
    _, reference = cpp_reference(1)
    assert result.robot == "PythonNao"
    assert [(i.decision.figure.left, i.decision.figure.right) for i in result.intervals] == \
        [(d[3], d[4]) for d in reference]
