"""Models, confidence functions, observers and the error handler written in
Python, run by the Core on its own threads."""

import gc
import sys
import threading
import time

import pytest

import hammer
from hammer import Core, CoreOptions, ForwardModel, InverseModel, ModelError, Signals, State, Stage


def state(**aspects):
    s = State.make()
    for name, value in aspects.items():
        s.put(name, value)
    return s


def echo_pair(name, aspect="x", inverse=None):
    """A pair that predicts its aspect unchanged."""

    def default_inverse(current, target):
        signals = Signals.make()
        signals.put(aspect, current.get(aspect))
        return signals

    def forward(signals):
        return state(**{aspect: signals.get(aspect)})

    return (hammer.SimpleInverseModel.make(name, [aspect], inverse or default_inverse),
            hammer.SimpleForwardModel.make(name, forward))


def exact(pair, actual, predicted):
    return 1.0 if actual.get("x") == predicted.get("x") else 0.0


@pytest.mark.parametrize("threads", [1, 2])
def test_a_raising_python_model_is_reported_with_pair_and_step_and_the_core_goes_on(threads):
    calls = []

    def failing(current, target):
        calls.append(current.get("x"))
        if calls == [1.0, 1.0, 2.0]:  # once, at step 2
            raise ZeroDivisionError("no division today")
        signals = Signals.make()
        signals.put("x", current.get("x"))
        return signals

    core = Core.make(CoreOptions(threads=threads))
    core.registerPair(*echo_pair("healthy"))
    core.registerPair(*echo_pair("flaky", inverse=failing))
    core.setConfidenceFunction(exact)
    for x in [1.0, 1.0, 2.0]:
        core.update(state(x=x))
    with pytest.raises(ModelError) as info:
        core.wait()
    error = info.value
    assert error.pair == "flaky" and error.step == 2 and error.stage == Stage.Inverse
    assert error.stage.description == "inverse model"
    assert isinstance(error.original, ZeroDivisionError)  # the Python exception keeps its type
    assert str(error.original) == "no division today"
    assert error.__cause__ is error.original
    assert "ZeroDivisionError: no division today" in error.traceback
    assert "in failing" in error.traceback and 'raise ZeroDivisionError("no division today")' in error.traceback
    assert "pair 'flaky' failed at step 2 in its inverse model" in str(error)
    assert isinstance(error, hammer.Error) and isinstance(error, RuntimeError)

    # The Core goes on: the failing pair lost its prediction, the healthy one did not.
    for x in [2.0, 2.0]:
        core.step(state(x=x))
    assert core.confidences() == {"healthy": 3.0, "flaky": 2.0}
    assert core.errorCount() == 1


def test_cpp_errors_inside_python_models_keep_their_class():
    def reads_a_missing_aspect(current, target):
        current.get("y")

    core = Core.make(CoreOptions(threads=1))
    core.registerPair(*echo_pair("p", inverse=reads_a_missing_aspect))
    core.setConfidenceFunction(exact)
    with pytest.raises(ModelError) as info:
        core.step(state(x=1.0))
    assert isinstance(info.value.original, hammer.MissingAspectError)
    assert info.value.original.aspect == "y"


def test_prediction_errors_and_bad_results_are_named():
    core = Core.make(CoreOptions(threads=1))
    inverse, _ = echo_pair("p")
    core.registerPair(inverse, hammer.SimpleForwardModel.make("p", lambda signals: State.make()))
    core.setConfidenceFunction(exact)
    with pytest.raises(hammer.PredictionError) as info:
        core.step(state(x=1.0))
    assert info.value.aspect == "x" and info.value.stage == Stage.Prediction

    core = Core.make(CoreOptions(threads=1))
    core.registerPair(hammer.SimpleInverseModel.make("q", ["x"], lambda c, t: {"x": 1}), echo_pair("q")[1])
    core.setConfidenceFunction(exact)
    with pytest.raises(ModelError, match="inverse model 'q' returned dict, not hammer.Signals"):
        core.step(state(x=1.0))


def test_non_finite_confidence():
    core = Core.make(CoreOptions(threads=1))
    core.registerPair(*echo_pair("p"))
    core.setConfidenceFunction(lambda pair, actual, predicted: float("nan"))
    core.step(state(x=1.0))
    with pytest.raises(hammer.NonFiniteConfidenceError) as info:
        core.step(state(x=1.0))
    assert info.value.stage == Stage.Confidence and info.value.pair == "p"


class Integrator(InverseModel):
    """A Python inverse model with memory: the sum of what it has seen."""

    def __init__(self, name):
        InverseModel.__init__(self, name, ["x"])
        self.total = 0.0

    def execute(self, current, target, dependencies):
        self.total += current.get("x")
        signals = Signals.make()
        signals.put("x", self.total)
        return signals


class Identity(ForwardModel):
    def __init__(self, name):
        super().__init__(name)

    def execute(self, signals):
        return state(x=signals.get("x"))


class Leader(InverseModel):
    """Depends on 'sum': sees its confidence as updated in this step."""

    def __init__(self):
        super().__init__("leader", ["x"], ["sum"])
        self.seen = []

    def execute(self, current, target, dependencies):
        self.seen.append(dict(dependencies))
        signals = Signals.make()
        signals.put("x", current.get("x"))
        return signals


def test_python_subclasses_of_the_models_live_as_long_as_the_core():
    core = Core.make(CoreOptions(threads=2))
    model = Integrator("sum")
    core.registerPair(model, Identity("sum"))
    leader = Leader()
    seen = leader.seen
    core.registerPair(leader, Identity("leader"))
    core.setConfidenceFunction(exact)
    del leader  # the Core keeps the Python objects alive
    gc.collect()
    for x in [1.0, 1.0, 2.0, 4.0]:  # what the integrator predicts, from step 1 on
        core.step(state(x=x))
    assert model.total == 8.0
    assert core.levels() == 2
    assert core.confidences() == {"sum": 3.0, "leader": 1.0}
    assert seen == [{"sum": 0.0}, {"sum": 1.0}, {"sum": 2.0}, {"sum": 3.0}]
    assert model.name == "sum" and model.subscriptions() == ["x"] and model.dependencies() == []
    assert isinstance(model.compute(state(x=1.0)), Signals)


def test_a_subclass_without_execute_is_reported():
    class Lazy(InverseModel):
        pass

    core = Core.make(CoreOptions(threads=1))
    core.registerPair(Lazy("lazy", ["x"]), Identity("lazy"))
    core.setConfidenceFunction(exact)
    with pytest.raises(ModelError, match="does not define execute"):
        core.step(state(x=1.0))


def test_registration_errors():
    core = Core.make()
    core.registerPair(*echo_pair("p"))
    with pytest.raises(hammer.RegistrationError) as info:
        core.registerPair(*echo_pair("p"))
    assert info.value.pair == "p" and isinstance(info.value, hammer.UsageError)
    with pytest.raises(hammer.RegistrationError, match="not registered"):
        core.registerPair(hammer.SimpleInverseModel.make("q", ["x"], ["missing"], lambda c, t, d: None),
                          echo_pair("q")[1])
    with pytest.raises(hammer.RegistrationError, match="not a callable"):
        hammer.SimpleForwardModel.make("f", 3)
    with pytest.raises(hammer.RegistrationError, match="not a hammer.InverseModel"):
        core.registerPair("inverse", echo_pair("r")[1])
    with pytest.raises(hammer.UsageError, match="no confidence function"):
        core.step(state(x=1.0))


def test_observers_and_the_error_handler_run_on_core_threads():
    core = Core.make(CoreOptions(threads=2))
    inverse, forward = echo_pair("p", inverse=lambda c, t: 1 / 0)
    core.registerPair(inverse, forward)
    core.registerPair(*echo_pair("ok"))
    core.setConfidenceFunction(exact)
    steps, errors, threads = [], [], set()

    def observer(info):
        threads.add(threading.get_ident())
        steps.append((info.step, info.failedPairs))
        core.setConfidence("ok", 10.0)  # setters apply at once from an observer

    core.addStepObserver(observer)
    core.setErrorHandler(lambda error: errors.append((type(error).__name__, error.pair, error.step)))
    for x in range(3):
        core.update(state(x=float(x)))
    with pytest.raises(ModelError):
        core.wait()
    assert steps == [(0, 1), (1, 1), (2, 1)]
    assert errors == [("ModelError", "p", 0), ("ModelError", "p", 1), ("ModelError", "p", 2)]
    assert core.confidence("ok") == 10.0
    core.setErrorHandler(None)
    with pytest.raises(ModelError):
        core.step(state(x=1.0))  # no handler: the error is only raised
    assert len(errors) == 3


@pytest.mark.parametrize("threads", [1, 2])
def test_an_exception_in_a_python_observer_does_not_kill_a_core_thread(threads):
    core = Core.make(CoreOptions(threads=threads))
    core.registerPair(*echo_pair("p"))
    core.setConfidenceFunction(exact)
    seen = []

    def observer(info):
        seen.append(info.step)
        if info.step == 1:
            raise KeyError("observer trouble")

    core.addStepObserver(observer)
    for x in range(4):
        core.update(state(x=1.0))
    with pytest.raises(ModelError) as info:
        core.wait()
    assert info.value.stage == Stage.Observer and info.value.pair == "" and info.value.step == 1
    assert isinstance(info.value.original, KeyError)
    for x in range(3):  # the Core's threads still run steps
        core.update(state(x=1.0))
    core.wait()
    assert seen == list(range(7)) and core.confidence("p") == 6.0


def test_no_deadlock_when_python_runs_on_core_threads_while_main_waits():
    # Many queued steps, Python models on two threads, a Python observer and
    # another Python thread reading confidences, all while main is in wait().
    core = Core.make(CoreOptions(threads=2, queueCapacity=4))
    for i in range(4):
        core.registerPair(*echo_pair("p%d" % i))
    core.setConfidenceFunction(exact)
    observed = []
    core.addStepObserver(lambda info: observed.append(core.confidences()["p0"]))
    stop = threading.Event()
    reads = []

    def reader():
        while not stop.is_set():
            reads.append(core.confidence("p1"))

    t = threading.Thread(target=reader)
    t.start()
    for _ in range(200):
        core.update(state(x=1.0))  # blocks when the queue is full: the GIL is given up
    core.wait()
    stop.set()
    t.join()
    assert core.confidences() == {"p%d" % i: 199.0 for i in range(4)}
    assert observed == [float(s) for s in range(200)]  # each observer sees its own step
    assert reads


def test_calling_the_core_from_a_model_is_a_usage_error():
    core = Core.make(CoreOptions(threads=1))

    def reentrant(current, target):
        core.wait()

    core.registerPair(*echo_pair("p", inverse=reentrant))
    core.setConfidenceFunction(exact)
    with pytest.raises(ModelError) as info:
        core.step(state(x=1.0))
    assert isinstance(info.value.original, hammer.UsageError)


def test_a_core_dropped_with_queued_python_steps_completes_them():
    seen = []

    def inverse(current, target):
        seen.append(current.get("x"))
        return Signals.make()

    core = Core.make(CoreOptions(threads=2))
    core.registerPair(hammer.SimpleInverseModel.make("p", ["x"], inverse),
                      hammer.SimpleForwardModel.make("p", lambda s: state(x=0.0)))
    core.setConfidenceFunction(lambda p, a, b: 0.0)
    for x in range(20):
        core.update(state(x=float(x)))
    del core  # the destructor finishes the 20 steps without holding the GIL
    gc.collect()
    assert seen == [float(x) for x in range(20)]


def test_pair_options_and_per_pair_confidence():
    core = Core.make(CoreOptions(threads=2, initialConfidence=1.0))
    core.registerPair(*echo_pair("a"), hammer.PairOptions(exclusionGroup="arm"))
    core.registerPair(*echo_pair("b"), hammer.PairOptions("arm", confidence=lambda p, a, b: -0.5))
    core.setConfidenceFunction(exact)
    for _ in range(3):
        core.step(state(x=1.0))
    assert core.confidences() == {"a": 3.0, "b": 0.0}
    core.resetConfidences()
    assert core.confidences() == {"a": 1.0, "b": 1.0}
    core.setConfidence("a", 5.0)
    core.resetConfidence("a")
    assert core.confidence("a") == 1.0
    with pytest.raises(hammer.UsageError, match="no pair named 'zz'"):
        core.confidence("zz")
    assert core.pairs() == ["a", "b"] and core.pairCount() == 2 and core.threads() == 2
    assert core.pending() == 0 and core.droppedSteps() == 0


def test_confidence_function_receives_copies_it_may_keep():
    kept = []

    def keeping(pair, actual, predicted):
        kept.append((actual, predicted))
        return 0.0

    core = Core.make(CoreOptions(threads=1))
    core.registerPair(*echo_pair("p"))
    core.setConfidenceFunction(keeping)
    for x in [1.0, 2.0, 3.0]:
        core.step(state(x=x))
    assert [(a.get("x"), p.get("x")) for a, p in kept] == [(2.0, 1.0), (3.0, 2.0)]


def test_wait_gives_up_the_gil_while_cpp_pairs_run():
    # C++ pairs only: while main is in wait(), another Python thread runs.
    core = Core.make(CoreOptions(threads=2, queueCapacity=4096))
    core.setConfidenceFunction(hammer.macarena.MacarenaConfidence())
    hammer.macarena.NaoRobot().registerPosePairs(core)
    angles = State.make()
    for name in hammer.skeleton.armAngleAspects():
        angles.put(name, 1.0)
    counter = [0]
    running = threading.Event()
    stop = threading.Event()

    def count():
        running.set()
        while not stop.is_set():
            counter[0] += 1
            time.sleep(0)  # gives the GIL back to whoever waits for it

    t = threading.Thread(target=count)
    t.start()
    running.wait()
    for _ in range(4000):
        core.update(angles)
    # No forced switch of threads: from here main holds the GIL until a
    # call gives it up, so the counter moves only if wait() does.
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        before = counter[0]
        core.wait()
        during = counter[0] - before
    finally:
        sys.setswitchinterval(interval)
    stop.set()
    t.join()
    assert core.completedSteps() == 4000
    assert during > 0


def test_the_interpreter_exits_cleanly_after_finishing_queued_python_steps():
    import subprocess
    import textwrap

    script = textwrap.dedent("""
        import atexit
        seen = []
        atexit.register(lambda: print("steps run before exit:", len(seen)))  # runs after hammer's
        import hammer
        def inverse(current, target):
            seen.append(current.get("x"))
            return hammer.Signals.make()
        core = hammer.Core.make(hammer.CoreOptions(threads=2, inlineThreshold=0.0))
        for i in range(3):
            core.registerPair(hammer.SimpleInverseModel.make("p%d" % i, ["x"], inverse),
                              hammer.SimpleForwardModel.make("p%d" % i, lambda s: hammer.State.make()))
        core.setConfidenceFunction(lambda pair, actual, predicted: 0.0)
        for i in range(50):
            state = hammer.State.make()
            state.put("x", float(i))
            core.update(state)
        # No wait(): the module finishes the steps at exit (and drops their
        # errors: the empty predictions lack "x").
    """)
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == "steps run before exit: 150"


def test_decay_and_a_child_reset_requested_by_a_python_model():
    core = Core.make(CoreOptions(threads=1))
    core.registerPair(*echo_pair("a"), hammer.PairOptions(decay=0.5))

    class Parent(InverseModel):
        """Asks for a reset of its child every second step."""

        def __init__(self):
            super().__init__("parent", ["x"], ["a"])
            self.reset = None
            self.steps = 0

        def execute(self, current, target, dependencies):
            self.steps += 1
            if self.steps % 2 == 0:
                self.reset.request()
            signals = Signals.make()
            signals.put("x", current.get("x"))
            return signals

    parent = Parent()
    core.registerPair(parent, Identity("parent"))
    parent.reset = hammer.ChildReset.attach(core, ["a"])
    assert parent.reset.children() == ["a"]
    core.setConfidenceFunction(exact)
    history = []
    for _ in range(4):
        core.step(state(x=1.0))
        history.append(core.confidence("a"))
    # c = 0.5 c + 1 from step 1 on; reset after steps 1 and 3.
    assert history == [0.0, 0.0, 1.0, 0.0]
    assert parent.reset.resets() == 2

    core = Core.make(CoreOptions(threads=1))
    core.registerPair(*echo_pair("a"), hammer.PairOptions(decay=0.5))
    core.setConfidenceFunction(exact)
    for _ in range(4):
        core.step(state(x=1.0))
    assert core.confidence("a") == 1.75  # 1, 1.5, 1.75
