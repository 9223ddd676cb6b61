#include <hammer/live/router.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace HAMMER {
namespace live {

BodyBank::~BodyBank() = default;
void BodyBank::retire(EventSink&) {}

namespace {

std::string seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f s", s);
  return buffer;
}

}  // namespace

BodyRouter::BodyRouter(const BankFactory& factory, EventSink& sink, const RouterOptions& options)
    : factory_(factory), sink_(sink), options_(options) {
  if (!(options.absence > 0) || !std::isfinite(options.absence)) {
    throw UsageError("RouterOptions::absence must be a positive number of seconds");
  }
  if (options.maxBodies == 0) throw UsageError("RouterOptions::maxBodies must be at least 1");
  if (!factory_) throw UsageError("BodyRouter needs a bank factory");
  bodies_.reserve(options.maxBodies);
}

BodyRouter::~BodyRouter() {
  if (finished_) return;
  try {
    finish();
  } catch (...) {
    // A destructor must not throw; finish() explicitly to see the error.
  }
}

void BodyRouter::retire(std::size_t index, double now, RetireReason reason) {
  Body body = std::move(bodies_[index]);
  bodies_.erase(bodies_.begin() + static_cast<std::ptrdiff_t>(index));
  {
    std::lock_guard<std::mutex> lock(statsMutex_);
    ++stats_.retired;
    if (reason == RetireReason::Capacity) ++stats_.capacity;
  }
  // The bank may still complete an interval that its last frames reached.
  body.bank->retire(sink_);
  sink_.bodyRetired(body.id, body.lastSeen, now, reason);
}

void BodyRouter::expire(double now) {
  for (std::size_t i = 0; i < bodies_.size();) {
    if (now - bodies_[i].lastSeen > options_.absence) {
      retire(i, now, RetireReason::Absent);
    } else {
      ++i;
    }
  }
}

void BodyRouter::push(const Frame& frame) {
  const double now = frame.skeleton.time;
  const std::int64_t id = frame.skeleton.body;
  expire(now);
  std::size_t index = 0;
  while (index < bodies_.size() && bodies_[index].id != id) ++index;
  if (index == bodies_.size()) {
    if (bodies_.size() >= options_.maxBodies) {
      std::size_t oldest = 0;
      for (std::size_t i = 1; i < bodies_.size(); ++i) {
        if (bodies_[i].lastSeen < bodies_[oldest].lastSeen) oldest = i;
      }
      sink_.notice("body " + std::to_string(id) + " appeared while " + std::to_string(bodies_.size()) +
                   " bodies are tracked (the most allowed, RouterOptions::maxBodies / --max-bodies): "
                   "retiring body " +
                   std::to_string(bodies_[oldest].id) + ", absent the longest (" +
                   seconds(now - bodies_[oldest].lastSeen) + ")");
      retire(oldest, now, RetireReason::Capacity);
    }
    Body body;
    body.id = id;
    body.lastSeen = now;
    body.bank = factory_(id);
    if (!body.bank) throw UsageError("the bank factory returned no bank for body " + std::to_string(id));
    bodies_.push_back(std::move(body));
    index = bodies_.size() - 1;
    {
      std::lock_guard<std::mutex> lock(statsMutex_);
      ++stats_.created;
    }
    sink_.bodyEntered(id, now);
  } else if (now < bodies_[index].lastSeen) {
    {
      std::lock_guard<std::mutex> lock(statsMutex_);
      ++stats_.outOfOrder;
    }
    sink_.notice("body " + std::to_string(id) + ": frame " + std::to_string(frame.sequence) + " at " +
                 seconds(now) + " is older than the body's previous frame (" +
                 seconds(bodies_[index].lastSeen) + "): ignored");
    return;
  }
  Body& body = bodies_[index];
  body.lastSeen = now;
  try {
    body.bank->frame(frame, sink_);
  } catch (const Error& e) {
    {
      std::lock_guard<std::mutex> lock(statsMutex_);
      ++stats_.failed;
    }
    sink_.notice("body " + std::to_string(id) + ": frame " + std::to_string(frame.sequence) + " at " +
                 seconds(now) + " not used: " + e.what());
    return;
  }
  std::lock_guard<std::mutex> lock(statsMutex_);
  ++stats_.frames;
}

void BodyRouter::finish() {
  while (!bodies_.empty()) retire(0, bodies_.front().lastSeen, RetireReason::End);
  finished_ = true;
  sink_.flush();
}

std::size_t BodyRouter::bodies() const {
  std::lock_guard<std::mutex> lock(statsMutex_);
  return static_cast<std::size_t>(stats_.created - stats_.retired);
}

RouterStats BodyRouter::stats() const {
  std::lock_guard<std::mutex> lock(statsMutex_);
  return stats_;
}

void run(SkeletonSource& source, BodyRouter& router, EventSink& sink) {
  source.setErrorHandler([&sink](const ParseError& e) { sink.malformed(e); });
  Frame frame;
  while (source.next(frame)) router.push(frame);
  router.finish();
}

}  // namespace live
}  // namespace HAMMER
