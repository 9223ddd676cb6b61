#!/usr/bin/python3
"""Tutorial 4 in Python, live input: examples/t04_live_udp.cpp with only the
language changed, printing the same lines. Skeleton rows over UDP, one model
bank per person (BodyRouter), events out as JSON lines.

It shows how to:
  * receive the project's CSV rows as UDP datagrams (live.UdpSource on
    127.0.0.1, port 0 picks a free one), the column layout sent first as a
    header datagram; the sender is Python's own socket module,
  * give every tracked person a bank of their own (live.BodyRouter with a
    Python callable body -> bank): the router creates a bank at a person's
    first frame, hands each bank only that person's frames, and retires it
    at the end,
  * turn a bank's Core into events (live.Event) and write them as JSON lines
    (live.JsonLinesSink), with the people's "entered" and "retired" lines,
    as hammer-live --events does.

The sender is this program too: it sends two people's right hands, body 1
raising its hand for ten frames, body 2 holding it for five then lowering
it, more slowly than the pair "lower" expects (3 cm a frame, not 5),
interleaved as a tracker sends them. Each bank holds three pairs (raise,
hold, lower: inverse model = the hand's velocity, forward model = where
that velocity takes the hand) and decides every five frames which explains
the hand best.

  socket ──datagrams──> UdpSource ──Frame──> BodyRouter ──> bank of body 1 (Core: raise, hold, lower) ──┐
                                                       ──> bank of body 2 (Core: raise, hold, lower) ──┴──>
                                                       JSON lines

The JSON lines' latency_ms is the time from a frame's arrival to its event
being written; this tutorial writes it as measured at the arrival (0) so
that its output can be compared. live.JsonLinesSink itself writes the real
latency.

Run:  PYTHONPATH=build/python /usr/bin/python3 python/examples/t04_live_udp.py
The output to expect ends the file; the ctest test example_t04_live_udp_python
checks it.
"""

import socket
import sys

from hammer import Core, OverflowPolicy, Signals, SimpleForwardModel, SimpleInverseModel, State, live
from hammer.skeleton import Joint

STEP = 0.05  # metres per frame of a moving hand
WINDOW = 5  # frames per decision
FRAME_PERIOD = 1.0 / 30


def register_move(core, name, velocity):
    """The hand's height moves by velocity per frame."""

    def inverse(current, target):
        command = Signals.make()
        command.put("hand_y", current.get("hand_y"))
        command.put("velocity", velocity)
        return command

    def forward(command):
        following = State.make()
        following.put("hand_y", command.get("hand_y") + command.get("velocity"))
        return following

    core.registerPair(SimpleInverseModel.make(name, ["hand_y"], inverse), SimpleForwardModel.make(name, forward))


def closeness(pair, actual, predicted):
    """1 for a perfect prediction, 0 for one a whole step off or worse."""
    return max(0.0, 1.0 - abs(actual.get("hand_y") - predicted.get("hand_y")) / STEP)


class HandBank:
    """One person's models: a Core of three pairs, a decision every WINDOW frames."""

    def __init__(self, body):
        self.body = body
        self.core = Core.make()
        register_move(self.core, "raise", STEP)
        register_move(self.core, "hold", 0.0)
        register_move(self.core, "lower", -STEP)
        self.core.setConfidenceFunction(closeness)
        self.frames = 0
        self.start = 0.0

    def frame(self, frame, sink):
        if self.frames % WINDOW == 0:
            self.start = frame.skeleton.time
        observation = State.make()
        observation.put("hand_y", frame.skeleton[Joint.RightHand].position.y)
        self.core.step(observation)
        self.frames += 1
        if self.frames % WINDOW != 0:
            return
        # The pair whose predictions earned the most over the window wins;
        # its share of what all earned says how clearly (a tie goes to the
        # first name in alphabetical order, as in the C++ tutorial).
        c = self.core.confidences()
        best = max(sorted(c), key=lambda name: c[name])
        total = sum(c.values())
        event = live.Event()
        event.kind = live.EventKind.Decision
        event.body = self.body
        event.time = frame.skeleton.time
        event.startTime = self.start
        event.label = best
        event.confidence = c[best] / total if total > 0 else 0.0
        event.index = self.frames // WINDOW
        sink.event(event)
        self.core.resetConfidences()


class ReproducibleJsonLines(live.JsonLinesSink):
    """JSON lines with the latency taken at the frame's arrival (see above)."""

    def event(self, event):
        sys.stdout.write(live.JsonLinesSink.format(event, latencyMs=0.0) + "\n")


def row(body, frame, y):
    """'1,0.033333,0,1.200,2': body, time, then the right hand's x, y, z."""
    return "%d,%.6f,0,%.3f,2" % (body, frame * FRAME_PERIOD, y)


def main():
    # The receiver: 127.0.0.1, a free port; a full queue makes the receiving
    # thread wait rather than drop (a replay; a live tracker keeps the
    # latest). Should a datagram be lost after all, the source ends 5 s
    # after the last.
    source = live.UdpSource(host="127.0.0.1", port=0, overflow=OverflowPolicy.Block, idleTimeout=5.0)

    # The sender: the header, then the rows as a tracker interleaves them.
    datagrams = ["body,time,right_hand_x,right_hand_y,right_hand_z"]
    for f in range(10):
        datagrams.append(row(1, f, 1.0 + STEP * f))
        datagrams.append(row(2, f, 1.2 if f < 5 else 1.2 - 0.03 * (f - 4)))
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sender:
        for d in datagrams:
            sender.sendto(d.encode(), ("127.0.0.1", source.port()))

    router = live.BodyRouter(HandBank, ReproducibleJsonLines())
    sent = len(datagrams) - 1  # the rows: the header is not a frame
    received = 0
    while received < sent:
        frame = source.next()
        if frame is None:
            break
        router.push(frame)
        received += 1
    router.finish()  # retires both people: the source has nothing more
    stats = source.stats()
    print("%d frames received, %d lost, %d malformed" % (stats.frames, stats.lost, stats.malformed))
    return 0 if received == sent else 1


if __name__ == "__main__":
    sys.exit(main())

"""Expected output:
{"body":1,"time":0.000000,"kind":"entered","label":"first frame"}
{"body":2,"time":0.000000,"kind":"entered","label":"first frame"}
{"body":1,"time":0.133333,"kind":"decision","label":"raise","confidence":1.0000,"start":0.000000,"index":1,"latency_ms":0.000}
{"body":2,"time":0.133333,"kind":"decision","label":"hold","confidence":1.0000,"start":0.000000,"index":1,"latency_ms":0.000}
{"body":1,"time":0.300000,"kind":"decision","label":"raise","confidence":1.0000,"start":0.166667,"index":2,"latency_ms":0.000}
{"body":2,"time":0.300000,"kind":"decision","label":"lower","confidence":0.6000,"start":0.166667,"index":2,"latency_ms":0.000}
{"body":1,"time":0.300000,"kind":"retired","label":"end","retired_at":0.300000}
{"body":2,"time":0.300000,"kind":"retired","label":"end","retired_at":0.300000}
20 frames received, 0 lost, 0 malformed
"""
