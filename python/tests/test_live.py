"""hammer.live from Python: the body router over sources (a recording, a
push source, standard input, a FIFO, a real UDP socket), sinks and banks
written in Python."""

import json
import locale
import os
import socket
import subprocess
import sys
import threading
import time

import pytest

import hammer
from hammer import live, skeleton
from conftest import RECORDING


def macarena_events(source):
    seen = []
    router = live.BodyRouter(live.macarenaBanks(hammer.macarena.NaoRobot()), seen.append)
    live.run(source, router)
    return seen


def test_recording_source_gives_hammer_live_macarena_events():
    events = macarena_events(live.RecordingSource(RECORDING))
    detections = [e for e in events if e.kind == live.EventKind.Detection]
    decisions = [e for e in events if e.kind == live.EventKind.Decision]
    # What hammer-live prints on the shipped recording (docs/live.md).
    assert len(decisions) == 96 and len(detections) == 3
    assert all(e.label == "macarena" for e in detections)


# A separate interpreter reading RecordingSource("-"): its standard input.
STDIN_PROGRAM = """
import hammer
from hammer import live
seen = []
router = live.BodyRouter(live.macarenaBanks(hammer.macarena.NaoRobot()), seen.append)
live.run(live.RecordingSource("-"), router)
for e in seen:
    print(e.kind, repr(e.time), e.label, repr(e.confidence))
"""


def printed(events):
    return ["%s %r %s %r" % (e.kind, e.time, e.label, e.confidence) for e in events]


def test_stdin_source_gives_the_files_events():
    with open(RECORDING, "rb") as recording:
        done = subprocess.run([sys.executable, "-c", STDIN_PROGRAM], stdin=recording, capture_output=True,
                              text=True, env=dict(os.environ), check=True)
    recorded = printed(macarena_events(live.RecordingSource(RECORDING)))
    assert len(recorded) > 96
    assert done.stdout.splitlines() == recorded


def test_fifo_source_gives_the_files_events(tmp_path):
    fifo = str(tmp_path / "frames")
    os.mkfifo(fifo)

    def write():
        with open(RECORDING, "rb") as recording, open(fifo, "wb") as out:
            out.write(recording.read())

    writer = threading.Thread(target=write)
    writer.start()
    read = printed(macarena_events(live.RecordingSource(fifo)))
    writer.join()
    assert read == printed(macarena_events(live.RecordingSource(RECORDING)))


def test_push_source_from_another_thread_gives_the_same_events():
    frames = skeleton.read(RECORDING).frames()
    source = live.PushSource(overflow=hammer.OverflowPolicy.Block)

    def produce():
        for frame in frames:
            source.push(frame)
        source.finish()

    producer = threading.Thread(target=produce)
    producer.start()
    pushed = macarena_events(source)
    producer.join()
    recorded = macarena_events(live.RecordingSource(RECORDING))
    assert [(e.kind, e.time, e.label, e.confidence) for e in pushed] == \
           [(e.kind, e.time, e.label, e.confidence) for e in recorded]


def test_udp_source_on_a_real_socket():
    source = live.UdpSource(port=0, overflow=hammer.OverflowPolicy.Block)
    recording = skeleton.read(RECORDING)
    header = "time," + ",".join("%s_%s" % (j, a) for j in recording.joints for a in "xyz")
    rows = []
    for i in range(len(recording)):
        cells = ["%.6f" % recording.times[i]]
        for j in range(len(recording.joints)):
            p = recording.positions[i, j]
            cells += ["" if not recording.tracked[i, j] else "%.6f" % v for v in p]
        rows.append(",".join(cells))
    sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    malformed = []
    source.setErrorHandler(malformed.append)
    received = []
    sender.sendto(header.encode(), ("127.0.0.1", source.port()))
    sender.sendto(b"not,a,row", ("127.0.0.1", source.port()))
    for row in rows[:50]:
        sender.sendto(row.encode(), ("127.0.0.1", source.port()))
    sender.close()
    for frame in source:
        received.append(frame)
        if len(received) == 50:
            source.close()
    assert len(malformed) == 1 and isinstance(malformed[0], hammer.ParseError)
    assert [f.skeleton.time for f in received] == pytest.approx(list(recording.times[:50]), abs=1e-6)
    assert source.stats().frames == 50 and source.stats().malformed == 1


class CountingBank:
    """A bank written in Python: a detection every tenth frame of its body."""

    def __init__(self, body):
        self.body, self.frames = body, 0

    def frame(self, frame, sink):
        self.frames += 1
        if self.frames % 10 == 0:
            event = live.Event()
            event.kind, event.body, event.time = live.EventKind.Detection, self.body, frame.skeleton.time
            event.label, event.numbers = "tenth", {"frames": float(self.frames)}
            sink.event(event)


class Sink:
    """A sink with every method."""

    def __init__(self):
        self.events, self.entered, self.retired, self.notices = [], [], [], []

    def event(self, event):
        self.events.append(event)

    def bodyEntered(self, body, time):
        self.entered.append(body)

    def bodyRetired(self, body, lastSeen, now, reason):
        self.retired.append((body, reason))

    def notice(self, message):
        self.notices.append(message)


def two_bodies(n):
    frames = []
    for i in range(n):
        for body in (3, 7):
            f = skeleton.Skeleton()
            f.time, f.body = i / 30.0, body
            f.set(skeleton.Joint.Head, skeleton.Vector3(0, 1, 2))
            frames.append(f)
    return frames


def test_python_banks_and_sink():
    sink = Sink()
    router = live.BodyRouter(CountingBank, sink, live.RouterOptions(maxBodies=4))
    for frame in two_bodies(30):
        router.push(frame)
    assert router.bodies() == 2
    assert router.retire(3) and not router.retire(42)
    router.finish()
    assert sink.entered == [3, 7]
    assert sink.retired == [(3, live.RetireReason.Requested), (7, live.RetireReason.End)]
    assert [(e.body, e.numbers["frames"]) for e in sink.events] == [(3, 10.0), (7, 10.0), (3, 20.0), (7, 20.0),
                                                                  (3, 30.0), (7, 30.0)]
    assert router.stats().frames == 60


def test_json_lines_sink_writes_hammer_live_lines(tmp_path):
    # The lines of hammer-live --events (docs/live.md), parsed back as JSON:
    # the lifecycle of both bodies around the Python bank's events.
    path = tmp_path / "events.jsonl"
    with open(path, "w") as out:
        router = live.BodyRouter(CountingBank, live.JsonLinesSink(out))
        for frame in two_bodies(10):
            router.push(frame)
        router.finish()
    lines = [json.loads(line) for line in path.read_text().splitlines()]
    assert [(line["kind"], line["body"]) for line in lines] == [
        ("entered", 3), ("entered", 7), ("detection", 3), ("detection", 7), ("retired", 3), ("retired", 7)]
    assert lines[2]["label"] == "tenth" and lines[2]["frames"] == 10 and lines[2]["time"] == round(9 / 30.0, 6)
    assert lines[4] == {"body": 3, "time": round(9 / 30.0, 6), "kind": "retired", "label": "end",
                        "retired_at": round(9 / 30.0, 6)}
    event = live.Event()
    event.body, event.label, event.confidence = 2, 'say "hi"\n', 0.5
    assert live.JsonLinesSink.format(event, latencyMs=1.5) == (
        '{"body":2,"time":0.000000,"kind":"decision","label":"say \\"hi\\"\\n","confidence":0.5000,'
        '"start":0.000000,"index":0,"latency_ms":1.500}')
    assert live.JsonLinesSink.formatEntered(4, 1.0) == \
        '{"body":4,"time":1.000000,"kind":"entered","label":"first frame"}'
    assert json.loads(live.JsonLinesSink.formatRetired(4, 1.0, 3.5, live.RetireReason.ClockJump)) == {
        "body": 4, "time": 1.0, "kind": "retired", "label": "clock-jump", "retired_at": 3.5}


@pytest.fixture
def decimal_comma():
    """LC_NUMERIC of a decimal-comma locale for the C++ code, as a host in
    Germany has it (ctest compiles de_DE.UTF-8 into LOCPATH)."""
    before = locale.setlocale(locale.LC_NUMERIC)
    for name in ("de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8"):
        try:
            locale.setlocale(locale.LC_NUMERIC, name)
            break
        except locale.Error:
            continue
    else:
        pytest.skip("no decimal-comma locale installed (ctest makes one: LOCPATH)")
    assert locale.localeconv()["decimal_point"] == ","
    yield
    locale.setlocale(locale.LC_NUMERIC, before)


def test_outputs_ignore_a_decimal_comma_locale(decimal_comma):
    event = live.Event()
    event.time, event.confidence, event.numbers = 1.5, 0.25, {"progress": 0.75}
    assert json.loads(live.JsonLinesSink.format(event, latencyMs=0.5)) == {
        "body": 0, "time": 1.5, "kind": "decision", "label": "", "confidence": 0.25, "start": 0.0, "index": 0,
        "latency_ms": 0.5, "progress": 0.75}
    assert json.loads(live.JsonLinesSink.formatRetired(1, 0.5, 2.5, live.RetireReason.Absent))["retired_at"] == 2.5
    assert repr(skeleton.Vector3(0.5, -1.25, 0.1)) == "Vector3(0.5, -1.25, 0.1)"


def test_a_python_banks_events_carry_their_frames_arrival():
    # An event made in Python has no arrival of its own: the router's sink
    # gives it its frame's, so that its latency_ms is the time since that
    # frame arrived (here bounded by the time the pushes took), not the time
    # since the clock's epoch (the machine's uptime).
    latencies = []
    router = live.BodyRouter(CountingBank, lambda e: latencies.append(json.loads(e.toJson())["latency_ms"]))
    start = time.monotonic()
    for frame in two_bodies(10):
        router.push(live.Frame(frame))
    elapsed_ms = (time.monotonic() - start) * 1e3
    router.finish()
    assert len(latencies) == 2
    assert all(0 <= latency <= elapsed_ms + 0.001 for latency in latencies), (latencies, elapsed_ms)


def test_an_exception_in_python_code_reaches_the_caller():
    def failing(event):
        raise ValueError("sink failed")

    router = live.BodyRouter(CountingBank, failing)
    frames = two_bodies(10)
    for frame in frames[:-2]:
        router.push(frame)
    with pytest.raises(ValueError, match="sink failed"):
        router.push(frames[-2])  # the tenth frame of body 3: an event
    # A hammer.Error raised by a bank is the router's to report: the frame is not used.
    class Strict:
        def __init__(self, body):
            pass

        def frame(self, frame, sink):
            frame.skeleton.position(skeleton.Joint.LeftHand)

    sink = Sink()
    strict = live.BodyRouter(Strict, sink)
    strict.push(frames[0])
    assert strict.stats().failed == 1 and "not used" in sink.notices[0]


def test_run_stops_on_a_python_error():
    def failing(event):
        raise KeyError("stop")

    source = live.RecordingSource(RECORDING)
    router = live.BodyRouter(live.macarenaBanks(hammer.macarena.NaoRobot()), failing)
    with pytest.raises(KeyError):
        live.run(source, router)
    assert source.stats().frames < 1446  # stopped at the first event, not at the end


def test_endpoints():
    assert live.parseUdpEndpoint("127.0.0.1:7001") == ("127.0.0.1", 7001)
    assert live.parseUdpEndpoint(":7002") == ("127.0.0.1", 7002)
    with pytest.raises(hammer.UsageError):
        live.parseUdpEndpoint("nowhere")
    assert live.defaultUdpHeader().startswith("body,time,")
