// hammer.live: the body router, its sources (a recording or stdin, UDP, a
// push source) and sinks and banks written in Python.

#include <pybind11/stl.h>

#include <chrono>
#include <exception>
#include <functional>
#include <memory>
#include <string>

#include <deque>
#include <mutex>

#include <hammer/live/events.hpp>
#include <hammer/live/gesture_bank.hpp>
#include <hammer/live/recorder.hpp>
#include <hammer/live/router.hpp>
#include <hammer/live/source.hpp>
#include <hammer/live/teacher.hpp>

#include "macarena_bank.hpp"
#include "recording.hpp"
#include "util/format.hpp"

namespace HAMMER {
namespace python {

namespace {

using namespace live;

// The first exception Python code raised inside the router (a sink, a
// bank): kept, so that it reaches the caller of push() or run() rather
// than being reported by the router as a frame it could not use.
struct PendingError {
  std::exception_ptr first;
  std::function<void()> stop;  // ends the run under way, if any
  void keep() {
    if (!first) first = std::current_exception();
    if (stop) stop();
  }
  void raise() {
    if (!first) return;
    std::exception_ptr e = first;
    first = nullptr;
    std::rethrow_exception(e);
  }
};

bool hasMethod(const py::object& o, const char* name) { return py::hasattr(o, name); }

// A sink written in Python: a callable f(event), or an object with event()
// and any of bodyEntered, bodyRetired, notice, malformed, flush.
class PySink : public EventSink {
 public:
  PySink(py::object sink, std::shared_ptr<PendingError> pending) : pending_(std::move(pending)) {
    if (hasMethod(sink, "event")) {
      object_ = PyRef(sink);
    } else if (PyCallable_Check(sink.ptr())) {
      callable_ = PyRef(sink);
    } else {
      throw UsageError("a sink is a callable f(event) or an object with an event() method, not " +
                       pythonTypeName(sink));
    }
  }
  void event(const Event& event) override {
    GilAcquire gil;
    if (callable_) return call([&] { callPython(callable_, event); });
    call([&] { callPython(PyRef(object_.object().attr("event")), event); });
  }
  void bodyEntered(std::int64_t body, double time) override { optional("bodyEntered", body, time); }
  void bodyRetired(std::int64_t body, double lastSeen, double now, RetireReason reason) override {
    optional("bodyRetired", body, lastSeen, now, reason);
  }
  void notice(const std::string& message) override { optional("notice", message); }
  void malformed(const ParseError& error) override {
    GilAcquire gil;
    if (!object_ || !hasMethod(object_.object(), "malformed")) return;
    call([&] {
      callPython(PyRef(object_.object().attr("malformed")),
                 exceptionToPython(std::make_exception_ptr(error)));
    });
  }
  void flush() override { optional("flush"); }

 private:
  template <class F>
  void call(F&& f) {
    try {
      f();
    } catch (const PythonException&) {
      pending_->keep();
    }
  }
  template <class... Args>
  void optional(const char* method, Args... args) {
    GilAcquire gil;
    if (!object_ || !hasMethod(object_.object(), method)) return;
    call([&] { callPython(PyRef(object_.object().attr(method)), args...); });
  }

  PyRef object_, callable_;
  std::shared_ptr<PendingError> pending_;
};

// The sink a Python bank is handed: an event made in Python cannot say when
// its frame arrived (Event has no arrival in Python), so it gets the
// arrival of the frame the bank is handling, as a C++ bank sets it; its
// latency_ms is then the real one, not the time since the clock's epoch.
class ArrivalSink : public EventSink {
 public:
  ArrivalSink(EventSink& next, Clock::time_point arrival) : next_(next), arrival_(arrival) {}
  void event(const Event& event) override {
    if (event.arrival != Clock::time_point{}) return next_.event(event);
    Event stamped = event;
    stamped.arrival = arrival_;
    next_.event(stamped);
  }
  void notice(const std::string& message) override { next_.notice(message); }

 private:
  EventSink& next_;
  Clock::time_point arrival_;
};

// A bank written in Python: an object with frame(frame, sink) and, if it
// likes, retire(sink). An Error it raises (hammer.MissingJointError, ...) is
// the router's to report, as for a C++ bank; anything else stops the run.
class PyBank : public BodyBank {
 public:
  PyBank(PyRef bank, std::shared_ptr<PendingError> pending)
      : bank_(std::move(bank)), pending_(std::move(pending)) {}
  void frame(const Frame& frame, EventSink& sink) override { call("frame", &frame, sink); }
  void retire(EventSink& sink) override { call("retire", nullptr, sink); }

 private:
  void call(const char* method, const Frame* frame, EventSink& next) {
    GilAcquire gil;
    const py::object& bank = bank_.object();
    if (!hasMethod(bank, method)) {
      if (frame == nullptr) return;
      throw UsageError("a bank (" + pythonTypeName(bank) + ") has no frame(frame, sink) method");
    }
    // At retirement no frame completes an event: its latency starts now.
    ArrivalSink sink(next, frame != nullptr ? frame->arrival : Clock::now());
    const py::object s = py::cast(static_cast<EventSink*>(&sink), py::return_value_policy::reference);
    try {
      if (frame != nullptr) {
        callPython(PyRef(bank.attr(method)), *frame, s);
      } else {
        callPython(PyRef(bank.attr(method)), s);
      }
    } catch (const PythonException& e) {
      const py::object error = e.exception().object();
      if (py::isinstance(error, py::module_::import("hammer").attr("Error"))) throw Error(e.what());
      pending_->keep();
    }
  }
  PyRef bank_;
  std::shared_ptr<PendingError> pending_;
};

// A BankFactory, or a Python callable body -> bank; resolved when the
// router is made, so that Python banks share the router's pending error.
struct PyBankFactory {
  BankFactory native;
  PyRef python;
  BankFactory resolve(const std::shared_ptr<PendingError>& pending) const {
    if (native) return native;
    PyRef make = python;
    return [make, pending](std::int64_t body) -> std::unique_ptr<BodyBank> {
      GilAcquire gil;
      py::object bank;
      try {
        bank = callPython(make, body);
      } catch (const PythonException&) {
        pending->keep();
        throw Error("the bank factory raised");
      }
      return std::unique_ptr<BodyBank>(new PyBank(PyRef(bank), pending));
    };
  }
};

PyBankFactory factoryOf(const py::object& value) {
  if (py::isinstance<PyBankFactory>(value)) return value.cast<PyBankFactory>();
  if (!PyCallable_Check(value.ptr()))
    throw UsageError("a bank factory is a hammer.live.BankFactory or a callable body -> bank, not " +
                     pythonTypeName(value));
  return PyBankFactory{BankFactory(), PyRef(value)};
}

// The router with the sink it refers to, in the order they must go.
struct PyRouter {
  std::shared_ptr<PendingError> pending = std::make_shared<PendingError>();
  std::unique_ptr<PySink> sink;
  std::unique_ptr<BodyRouter> router;
  std::uint64_t pushed = 0;
  PyRouter(const py::object& factory, const py::object& sinkObject, const RouterOptions& options) {
    const PyBankFactory f = factoryOf(factory);
    sink.reset(new PySink(sinkObject, pending));
    router.reset(new BodyRouter(f.resolve(pending), *sink, options));
  }
  ~PyRouter() {
    // ~BodyRouter retires the bodies: their banks and the sink take the GIL themselves.
    py::gil_scoped_release release;
    router.reset();
  }
};

template <class F>
void routed(PyRouter& r, F&& f) {
  {
    py::gil_scoped_release release;
    f();
  }
  r.pending->raise();
}

py::object nextFrame(SkeletonSource& source) {
  Frame frame;
  bool more = false;
  {
    py::gil_scoped_release release;
    more = source.next(frame);
  }
  if (!more) return py::none();
  return py::cast(frame);
}

SourceOptions queueOptions(std::size_t capacity, OverflowPolicy overflow) {
  SourceOptions o;
  o.capacity = capacity;
  o.overflow = overflow;
  return o;
}

py::dict textOf(const Event& e) {
  py::dict d;
  for (const auto& kv : e.text) d[py::str(kv.first)] = kv.second;
  return d;
}
py::dict numbersOf(const Event& e) {
  py::dict d;
  for (const auto& kv : e.numbers) d[py::str(kv.first)] = kv.second;
  return d;
}

// hammer-live's JSON lines (live::JsonLinesSink) written to a Python file
// object: what a Python program passes as a router's sink to print them.
class PyJsonLines {
 public:
  explicit PyJsonLines(py::object file) : file_(std::move(file)) {}
  void event(const Event& e) { write(JsonLinesSink::format(e)); }
  void bodyEntered(std::int64_t body, double time) { write(JsonLinesSink::formatEntered(body, time)); }
  void bodyRetired(std::int64_t body, double lastSeen, double now, RetireReason reason) {
    write(JsonLinesSink::formatRetired(body, lastSeen, now, reason));
  }
  void flush() {
    if (hasMethod(file_, "flush")) file_.attr("flush")();
  }
  // The latency written is @p latencyMs if given, else measured now.
  static std::string format(const Event& e, const py::object& latencyMs) {
    if (latencyMs.is_none()) return JsonLinesSink::format(e);
    const std::chrono::duration<double, std::milli> latency(latencyMs.cast<double>());
    return JsonLinesSink::format(e, e.arrival + std::chrono::duration_cast<Clock::duration>(latency));
  }

 private:
  // A line at a time and flushed, as JsonLinesSink does, so that a reader
  // at the other end of a pipe sees each at once.
  void write(std::string line) {
    line += '\n';
    file_.attr("write")(line);
    flush();
  }
  py::object file_;
};

// A Teacher and what it told since news() was last called (its notify
// runs on the learning thread, which never takes the GIL: Python reads
// the news when it asks).
struct PyTeacher {
  struct News {
    std::mutex mutex;
    std::vector<ControlReply> items;
  };
  std::shared_ptr<News> news = std::make_shared<News>();
  std::unique_ptr<Teacher> teacher;
  PyTeacher(const py::object& models, std::size_t demonstrations, double contextSeconds,
            learned::ConfidenceMode mode) {
    TeacherOptions o;
    o.demonstrations = demonstrations;
    o.contextSeconds = contextSeconds;
    o.mode = mode;
    const std::shared_ptr<News> n = news;
    o.notify = [n](const ControlReply& r) {
      std::lock_guard<std::mutex> lock(n->mutex);
      n->items.push_back(r);
    };
    std::shared_ptr<const learned::ModelSet> start;
    if (!models.is_none())
      start = std::make_shared<const learned::ModelSet>(models.cast<learned::ModelSet>());
    teacher.reset(new Teacher(o, start));
  }
  ~PyTeacher() {
    // Waits for a learning under way, which takes no GIL.
    py::gil_scoped_release release;
    teacher.reset();
  }
  ControlReply command(const std::string& line) {
    py::gil_scoped_release release;
    return teacher->command(line);
  }
};

// A command word for a name: quoted when it holds a blank.
std::string word(const std::string& name) {
  return name.find_first_of(" \t") == std::string::npos ? name : "\"" + name + "\"";
}

}  // namespace

void defineLive(py::module_& parent) {
  py::module_ m = parent.def_submodule(
      "live",
      "Live skeleton streams (a recording or stdin, UDP datagrams, frames pushed from Python) routed to one "
      "model bank per tracked body, whose events go to a sink (any Python callable).");
  m.attr("__name__") = "hammer.live";

  py::enum_<EventKind>(m, "EventKind", "What an event reports.")
      .value("Decision", EventKind::Decision)
      .value("Detection", EventKind::Detection)
      .value("Anticipation", EventKind::Anticipation)
      .value("Execution", EventKind::Execution);
  py::enum_<RetireReason>(m, "RetireReason", "Why a body's bank was retired.")
      .value("Absent", RetireReason::Absent)
      .value("Capacity", RetireReason::Capacity)
      .value("Requested", RetireReason::Requested)
      .value("End", RetireReason::End)
      .value("ClockJump", RetireReason::ClockJump);

  py::class_<Event>(m, "Event",
                    "One decision or detection of one body. Learned gestures: label = the gesture's name, "
                    "numbers 'gesture' (its label) and 'progress', text 'mode' and 'trigger' ('detector' or "
                    "'posterior').")
      .def(py::init<>())
      .def_readwrite("kind", &Event::kind)
      .def_readwrite("body", &Event::body)
      .def_readwrite("time", &Event::time, "Timestamp (s) of the last frame the event covers.")
      .def_readwrite("startTime", &Event::startTime, "Timestamp (s) of its first frame.")
      .def_readwrite("label", &Event::label)
      .def_readwrite("confidence", &Event::confidence)
      .def_readwrite("index", &Event::index)
      .def_property(
          "text", &textOf,
          [](Event& e, const std::map<std::string, std::string>& d) { e.text.assign(d.begin(), d.end()); },
          "Recogniser-specific text fields (a dict copy; assign a dict to change them).")
      .def_property(
          "numbers", &numbersOf,
          [](Event& e, const std::map<std::string, double>& d) { e.numbers.assign(d.begin(), d.end()); },
          "Recogniser-specific numbers (a dict copy; assign a dict to change them).")
      .def(
          "toJson", [](const Event& e) { return JsonLinesSink::format(e); },
          "The JSON line hammer-live --events writes for it (latency_ms measured now).")
      .def("__repr__", [](const Event& e) {
        return "<hammer.live.Event " + std::string(toString(e.kind)) + " body " + std::to_string(e.body) +
               " '" + e.label + "' at " + format::fixed(e.time, 6) + ">";
      });

  py::class_<EventSink>(
      m, "EventSink",
      "The router's sink as a bank written in Python sees it: emit its events with event(). "
      "Valid only during the bank's call.")
      .def("event", &EventSink::event, "event"_a)
      .def("notice", &EventSink::notice, "message"_a);

  py::class_<PyJsonLines>(
      m, "JsonLinesSink",
      "hammer-live's JSON lines (docs/live.md), one line per event and per body entered or retired, "
      "written to file (default: sys.stdout) and flushed: pass it to a BodyRouter as its sink. The "
      "static format, formatEntered and formatRetired give the lines themselves.")
      .def(py::init([](const py::object& file) {
             return PyJsonLines(file.is_none() ? py::module_::import("sys").attr("stdout") : file);
           }),
           "file"_a = py::none())
      .def("event", &PyJsonLines::event, "event"_a)
      .def("bodyEntered", &PyJsonLines::bodyEntered, "body"_a, "time"_a)
      .def("bodyRetired", &PyJsonLines::bodyRetired, "body"_a, "lastSeen"_a, "now"_a, "reason"_a)
      .def("flush", &PyJsonLines::flush)
      .def_static("format", &PyJsonLines::format, "event"_a, "latencyMs"_a = py::none(),
                  "The JSON line of event (no line break); latency_ms is latencyMs if given, else "
                  "measured now from the arrival of the frame that completed the event.")
      .def_static("formatEntered", &JsonLinesSink::formatEntered, "body"_a, "time"_a,
                  "The line of kind 'entered' of a body's first frame.")
      .def_static("formatRetired", &JsonLinesSink::formatRetired, "body"_a, "lastSeen"_a, "now"_a, "reason"_a,
                  "The line of kind 'retired': time lastSeen, retired_at now, the reason as label.");

  py::class_<Frame>(m, "Frame", "One frame of one body, as a source delivers it.")
      .def(py::init([](const skeleton::Skeleton& s, std::uint64_t sequence) {
             Frame f;
             f.skeleton = s;
             f.arrival = Clock::now();
             f.sequence = sequence;
             return f;
           }),
           "skeleton"_a, "sequence"_a = 0)
      .def_readwrite("skeleton", &Frame::skeleton,
                     "The joints; skeleton.body is the body id, skeleton.time (s).")
      .def_readwrite("sequence", &Frame::sequence,
                     "1-based number of the line, datagram or push that carried it.");

  py::class_<SourceStats>(m, "SourceStats", "Counters of a source.")
      .def_readonly("frames", &SourceStats::frames)
      .def_readonly("dropped", &SourceStats::dropped)
      .def_readonly("malformed", &SourceStats::malformed)
      .def_readonly("skipped", &SourceStats::skipped)
      .def_readonly(
          "lost", &SourceStats::lost,
          "Datagrams the kernel dropped before they were read (UdpSource; 0 where it does not say).");

  using Release = py::call_guard<py::gil_scoped_release>;
  py::class_<SkeletonSource>(
      m, "SkeletonSource",
      "Where frames come from. Iterate over it (or call next()) for its frames; malformed "
      "input goes to the error handler and the stream goes on.")
      .def("next", &nextFrame, "The next Frame (waiting for it), or None once the source has ended.")
      .def("close", &SkeletonSource::close, Release(), "Ends the source from any thread.")
      .def("name", &SkeletonSource::name)
      .def("stats", &SkeletonSource::stats)
      .def(
          "setErrorHandler",
          [](SkeletonSource& s, const py::object& handler) {
            SkeletonSource::ErrorHandler h;
            if (!handler.is_none()) {
              PyRef f(handler);
              h = [f](const ParseError& e) {
                GilAcquire gil;
                callPython(f, exceptionToPython(std::make_exception_ptr(e)));
              };
            }
            s.setErrorHandler(h);
          },
          "handler"_a, "Calls handler(ParseError) with every malformed line or datagram (None: count only).")
      .def(
          "setRetireHandler",
          [](SkeletonSource& s, const py::object& handler) {
            SkeletonSource::RetireHandler h;
            if (!handler.is_none()) {
              PyRef f(handler);
              h = [f](std::int64_t body) {
                GilAcquire gil;
                callPython(f, body);
              };
            }
            s.setRetireHandler(h);
          },
          "handler"_a, "Calls handler(body) when the producer says the body has gone.")
      .def("__iter__", [](py::object self) { return self; })
      .def("__next__", [](SkeletonSource& s) {
        py::object f = nextFrame(s);
        if (f.is_none()) throw py::stop_iteration();
        return f;
      });

  py::class_<PushSource, SkeletonSource>(m, "PushSource", "Frames pushed from any thread, taken by next().")
      .def(py::init([](const std::string& name, std::size_t capacity, OverflowPolicy overflow) {
             return new PushSource(name, queueOptions(capacity, overflow));
           }),
           "name"_a = "push", "capacity"_a = SourceOptions().capacity,
           "overflow"_a = SourceOptions().overflow)
      .def(
          "push", [](PushSource& s, const skeleton::Skeleton& frame) { return s.push(frame); }, "skeleton"_a,
          Release(), "Queues one frame (skeleton.body says whose); False once finished or closed.")
      .def("retire", &PushSource::retire, "body"_a, Release(), "Queues a request to retire body.")
      .def(
          "finish", [](PushSource& s) { s.finish(); }, Release(),
          "The producer is done: next() returns the queued frames, then None.")
      .def("queued", &PushSource::queued);
  py::class_<RecordingSource, SkeletonSource>(
      m, "RecordingSource", "A recording read as it arrives: a file, stdin ('-') or a FIFO, in any format.")
      .def(
          py::init([](const std::string& path, OverflowPolicy overflow, std::size_t capacity) {
            // Opening a FIFO waits for its writer, which may be Python code on another thread.
            py::gil_scoped_release release;
            return new RecordingSource(path, queueOptions(capacity, overflow));
          }),
          "path"_a, "overflow"_a = OverflowPolicy::Block, "capacity"_a = SourceOptions().capacity,
          "Block (default) reads on the consumer's thread and loses nothing; KeepLatest reads on a thread of "
          "its own and drops the oldest frames when the consumer falls behind.")
      .def("comments", &RecordingSource::comments);
  py::class_<UdpSource, SkeletonSource>(
      m, "UdpSource",
      "Frames from UDP datagrams, one CSV row each (a datagram starting with a "
      "column name is a header).")
      .def(py::init([](const std::string& host, unsigned short port, const std::string& header,
                       std::size_t capacity, OverflowPolicy overflow, double idleTimeout) {
             UdpOptions o;
             o.host = host;
             o.port = port;
             o.header = header;
             o.queue = queueOptions(capacity, overflow);
             o.idleTimeout = idleTimeout;
             return new UdpSource(o);
           }),
           "host"_a = UdpOptions().host, "port"_a = UdpOptions().port, "header"_a = "",
           "capacity"_a = SourceOptions().capacity, "overflow"_a = OverflowPolicy::KeepLatest,
           "idleTimeout"_a = 0.0,
           "Binds host:port (port 0 picks a free one). Raises SourceError if it cannot.")
      .def("port", &UdpSource::port, "The port actually bound.");
  m.def("defaultUdpHeader", &defaultUdpHeader, "The datagram layout when no header was sent.");
  m.def(
      "parseUdpEndpoint",
      [](const std::string& text) {
        UdpOptions o;
        parseUdpEndpoint(text, o);
        return py::make_tuple(o.host, o.port);
      },
      "text"_a, "(host, port) of 'HOST:PORT', '[v6]:PORT', ':PORT' or 'PORT'.");

  py::class_<PyBankFactory>(m, "BankFactory",
                            "Makes the bank of each new body: a C++ factory (gestureBanks, macarenaBanks, "
                            "combineBanks) or a Python callable body -> bank, the bank an object with "
                            "frame(frame, sink) and optionally retire(sink).")
      .def(py::init([](const py::object& f) { return factoryOf(f); }), "factory"_a);
  m.def(
      "gestureBanks",
      [](const learned::ModelSet& models, learned::ConfidenceMode mode) {
        return PyBankFactory{live::gestureBanks(std::make_shared<const learned::ModelSet>(models), mode),
                             PyRef()};
      },
      "models"_a, "mode"_a = learned::ConfidenceMode::Probabilistic,
      "One learned.GestureRecogniser per body, its detections as events (hammer-live --models).");
  m.def(
      "macarenaBanks",
      [](const py::object& robot, double interval) {
        macarena::RecogniserOptions o;
        o.interval = interval;
        macarena::RobotPairs& pairs = robot.cast<macarena::RobotPairs&>();
        const BankFactory make = tools::macarenaBanks(pairs, o);
        PyRef keep(robot);  // the banks refer to the robot
        return PyBankFactory{[make, keep](std::int64_t body) { return make(body); }, PyRef()};
      },
      "robot"_a, "interval"_a = 0.5, "One Macarena recogniser per body (hammer-live without --models).");
  m.def(
      "combineBanks",
      [](const std::vector<py::object>& factories) {
        std::vector<BankFactory> all;
        for (const py::object& f : factories) {
          const PyBankFactory p = factoryOf(f);
          if (!p.native) throw UsageError("combineBanks() takes C++ factories (gestureBanks, macarenaBanks)");
          all.push_back(p.native);
        }
        return PyBankFactory{combineBanks(all), PyRef()};
      },
      "factories"_a, "One bank per body holding one bank of each factory, in order.");

  py::class_<ControlReply>(m, "ControlReply", "The answer to one teaching command.")
      .def_readonly("ok", &ControlReply::ok, "False: the command was refused and changed nothing.")
      .def_readonly("text", &ControlReply::text, "What was done, or what was wrong (one line).")
      .def("__bool__", [](const ControlReply& r) { return r.ok; })
      .def("__repr__", [](const ControlReply& r) {
        return std::string("ControlReply(") + (r.ok ? "ok" : "error") + ": " + r.text + ")";
      });
  py::class_<StreamRecorder>(m, "StreamRecorder",
                             "Writes every frame its banks get as the project's CSV with a body and a label "
                             "column (hammer-live --record); the label is what a Teacher was being shown.")
      .def(py::init<const std::string&>(), "path"_a)
      .def("flush", &StreamRecorder::flush)
      .def("rows", &StreamRecorder::rows, "Rows written.")
      .def("path", &StreamRecorder::path);
  m.def(
      "recordingBanks",
      [](const py::object& recorder) {
        StreamRecorder& r = recorder.cast<StreamRecorder&>();
        const BankFactory make = recordingBanks(r);
        PyRef keep(recorder);  // the banks write to the recorder
        return PyBankFactory{[make, keep](std::int64_t body) { return make(body); }, PyRef()};
      },
      "recorder"_a, "Banks that write each frame of their body to recorder, unlabelled (no teaching).");
  py::class_<PyTeacher>(
      m, "Teacher",
      "Live teaching (hammer-live --control): between teach(NAME) and done() a body's frames are one "
      "demonstration; after `demonstrations` of them the gesture is learned in the background, as "
      "hammer-train learns it, and every body of banks() recognises it from its next frame. command(line) "
      "takes the command lines of hammer-live (teach NAME [BODY], done, cancel, forget NAME, save FILE, "
      "status), from any thread; news() gives what completed since (a gesture learned).")
      .def(py::init<const py::object&, std::size_t, double, learned::ConfidenceMode>(),
           "models"_a = py::none(), "demonstrations"_a = TeacherOptions().demonstrations,
           "contextSeconds"_a = TeacherOptions().contextSeconds,
           "mode"_a = learned::ConfidenceMode::Probabilistic)
      .def("command", &PyTeacher::command, "line"_a, "Runs one command line; never raises for what it says.")
      .def(
          "teach",
          [](PyTeacher& t, const std::string& name, const py::object& body) {
            return t.command("teach " + word(name) +
                             (body.is_none() ? "" : " " + py::str(body).cast<std::string>()));
          },
          "name"_a, "body"_a = py::none(),
          "The frames of body (default: the one that entered last) from now on "
          "are a demonstration of name.")
      .def("done", [](PyTeacher& t) { return t.command("done"); })
      .def("cancel", [](PyTeacher& t) { return t.command("cancel"); })
      .def(
          "forget", [](PyTeacher& t, const std::string& name) { return t.command("forget " + word(name)); },
          "name"_a)
      .def(
          "save", [](PyTeacher& t, const std::string& path) { return t.command("save " + word(path)); },
          "path"_a,
          "Writes the gestures in use as a model file (learned.readModelSet, hammer-eval --models read it).")
      .def("status", [](PyTeacher& t) { return t.teacher->status(); })
      .def(
          "models",
          [](PyTeacher& t) -> py::object {
            const std::shared_ptr<const learned::ModelSet> m = t.teacher->models();
            if (!m) return py::none();
            return py::cast(*m);
          },
          "A copy of the gestures in use (None: none yet).")
      .def(
          "wait",
          [](PyTeacher& t) {
            py::gil_scoped_release release;
            t.teacher->wait();
          },
          "Waits until no learning is queued or under way.")
      .def(
          "news",
          [](PyTeacher& t) {
            std::lock_guard<std::mutex> lock(t.news->mutex);
            std::vector<ControlReply> out;
            out.swap(t.news->items);
            return out;
          },
          "What completed since the last call (learned, failed, a demonstration cut short), oldest first.")
      .def(
          "banks",
          [](const py::object& self, const py::object& recorder) {
            PyTeacher& t = self.cast<PyTeacher&>();
            StreamRecorder* r = recorder.is_none() ? nullptr : &recorder.cast<StreamRecorder&>();
            const BankFactory make = t.teacher->banks(r);
            PyRef keep(self), keepRecorder(recorder);  // the banks refer to both
            return PyBankFactory{[make, keep, keepRecorder](std::int64_t body) { return make(body); },
                                 PyRef()};
          },
          "recorder"_a = py::none(),
          "Banks for BodyRouter: per body the teacher's (it collects the demonstrations and writes each "
          "frame, "
          "labelled, to recorder if given), then the gestures in use. They can be combined with "
          "combineBanks.");

  py::class_<RouterOptions>(m, "RouterOptions", "Settings of a BodyRouter.")
      .def(py::init([](double absence, std::size_t maxBodies) {
             RouterOptions o;
             o.absence = absence;
             o.maxBodies = maxBodies;
             return o;
           }),
           "absence"_a = RouterOptions().absence, "maxBodies"_a = RouterOptions().maxBodies)
      .def_readwrite("absence", &RouterOptions::absence,
                     "Seconds of frame time before an absent body is retired.")
      .def_readwrite("maxBodies", &RouterOptions::maxBodies);
  py::class_<RouterStats>(m, "RouterStats", "Counters of a router.")
      .def_readonly("frames", &RouterStats::frames)
      .def_readonly("created", &RouterStats::created)
      .def_readonly("retired", &RouterStats::retired)
      .def_readonly("capacity", &RouterStats::capacity)
      .def_readonly("outOfOrder", &RouterStats::outOfOrder)
      .def_readonly("failed", &RouterStats::failed);

  py::class_<PyRouter>(
      m, "BodyRouter",
      "Routes frames to one bank per body; every event and lifecycle change goes to the sink. An "
      "exception raised by Python code in a sink or bank (other than a hammer.Error of a "
      "bank, which the router reports as a frame not used) stops the run and is raised by "
      "push() or run().")
      .def(py::init<const py::object&, const py::object&, const RouterOptions&>(), "factory"_a, "sink"_a,
           "options"_a = RouterOptions())
      .def(
          "push",
          [](PyRouter& r, const py::object& value) {
            Frame frame;
            if (py::isinstance<Frame>(value)) {
              frame = value.cast<Frame>();
            } else {
              frame.skeleton = value.cast<skeleton::Skeleton>();
              frame.arrival = Clock::now();
              frame.sequence = r.pushed + 1;
            }
            ++r.pushed;
            routed(r, [&] { r.router->push(frame); });
          },
          "frame"_a, "Routes one Frame (or Skeleton) to its body's bank.")
      .def(
          "expire", [](PyRouter& r, double now) { routed(r, [&] { r.router->expire(now); }); }, "now"_a,
          "Retires the bodies absent for longer than the absence at timestamp now.")
      .def(
          "retire",
          [](PyRouter& r, std::int64_t body) {
            bool done = false;
            routed(r, [&] { done = r.router->retire(body); });
            return done;
          },
          "body"_a, "Retires body now; False if it is not tracked.")
      .def(
          "finish", [](PyRouter& r) { routed(r, [&] { r.router->finish(); }); },
          "Retires every body and flushes the sink.")
      .def("bodies", [](const PyRouter& r) { return r.router->bodies(); })
      .def("stats", [](const PyRouter& r) { return r.router->stats(); })
      .def("options", [](const PyRouter& r) { return r.router->options(); });

  m.def(
      "run",
      [](SkeletonSource& source, PyRouter& r) {
        r.pending->stop = [&source] { source.close(); };
        try {
          routed(r, [&] { run(source, *r.router, *r.sink); });
        } catch (...) {
          r.pending->stop = nullptr;
          throw;
        }
        r.pending->stop = nullptr;
      },
      "source"_a, "router"_a,
      "Reads source to its end, routing every frame (malformed input goes to the sink's malformed()), then "
      "finishes the router. The GIL is given up while C++ banks run.");
}

}  // namespace python
}  // namespace HAMMER
