#include <hammer/live/router.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

namespace HAMMER {
namespace live {

BodyBank::~BodyBank() = default;
void BodyBank::retire(EventSink&) {}

namespace {

// The banks of one body, one per factory of combineBanks().
class CombinedBank : public BodyBank {
 public:
  explicit CombinedBank(std::vector<std::unique_ptr<BodyBank>> banks) : banks_(std::move(banks)) {}

  void frame(const Frame& frame, EventSink& sink) override {
    each([&](BodyBank& bank) { bank.frame(frame, sink); });
  }
  void retire(EventSink& sink) override {
    each([&](BodyBank& bank) { bank.retire(sink); });
  }

 private:
  // Runs @p call on every bank, then rethrows the first Error one threw:
  // a bank that cannot use a frame does not keep it from the others.
  template <class Call>
  void each(Call&& call) {
    std::exception_ptr first;
    for (const std::unique_ptr<BodyBank>& bank : banks_) {
      try {
        call(*bank);
      } catch (const Error&) {
        if (!first) first = std::current_exception();
      }
    }
    if (first) std::rethrow_exception(first);
  }

  std::vector<std::unique_ptr<BodyBank>> banks_;
};

std::string seconds(double s) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f s", s);
  return buffer;
}

}  // namespace

BankFactory combineBanks(const std::vector<BankFactory>& factories) {
  if (factories.empty()) throw UsageError("combineBanks needs at least one bank factory");
  for (const BankFactory& f : factories) {
    if (!f) throw UsageError("combineBanks: a bank factory is empty");
  }
  if (factories.size() == 1) return factories.front();
  return [factories](std::int64_t body) -> std::unique_ptr<BodyBank> {
    std::vector<std::unique_ptr<BodyBank>> banks;
    for (const BankFactory& f : factories) {
      std::unique_ptr<BodyBank> bank = f(body);
      if (!bank) return nullptr;  // the router reports a factory that returned none
      banks.push_back(std::move(bank));
    }
    return std::unique_ptr<BodyBank>(new CombinedBank(std::move(banks)));
  };
}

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

void BodyRouter::retireAt(std::size_t index, double now, RetireReason reason) {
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
      retireAt(i, now, RetireReason::Absent);
    } else {
      ++i;
    }
  }
}

bool BodyRouter::retire(std::int64_t body) {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].id == body) {
      retireAt(i, bodies_[i].lastSeen, RetireReason::Requested);
      return true;
    }
  }
  return false;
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
      retireAt(oldest, now, RetireReason::Capacity);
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
  while (!bodies_.empty()) retireAt(0, bodies_.front().lastSeen, RetireReason::End);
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
  source.setRetireHandler([&router](std::int64_t body) { router.retire(body); });
  Frame frame;
  while (source.next(frame)) router.push(frame);
  router.finish();
}

}  // namespace live
}  // namespace HAMMER
