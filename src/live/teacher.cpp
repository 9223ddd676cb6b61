#include <hammer/live/teacher.hpp>

#include <time.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <utility>

#include <hammer/errors.hpp>
#include <hammer/live/recorder.hpp>

#include "util/format.hpp"

namespace HAMMER {
namespace live {

namespace {

const char* const kCommands = "teach NAME [BODY], done, cancel, forget NAME, save FILE or status";

// Frames a body keeps for the context of a demonstration, whatever its clock says.
constexpr std::size_t kMaxContextFrames = 10000;
// Frames one demonstration holds at most (ten minutes at 30 Hz): memory stays bounded.
constexpr std::size_t kMaxShownFrames = 18000;

// Words of a command line: runs of non-blank characters, or "quoted" text.
bool splitWords(const std::string& line, std::vector<std::string>& words, std::string& problem) {
  std::size_t i = 0;
  while (i < line.size()) {
    if (std::isspace(static_cast<unsigned char>(line[i]))) {
      ++i;
      continue;
    }
    if (line[i] == '"') {
      const std::size_t end = line.find('"', i + 1);
      if (end == std::string::npos) {
        problem = "a quote at column " + std::to_string(i + 1) + " is not closed";
        return false;
      }
      words.push_back(line.substr(i + 1, end - i - 1));
      i = end + 1;
      continue;
    }
    std::size_t end = i;
    while (end < line.size() && !std::isspace(static_cast<unsigned char>(line[end]))) ++end;
    words.push_back(line.substr(i, end - i));
    i = end;
  }
  return true;
}

// What a gesture may be called: a CSV label (the recording's label column) that is not a null one.
std::string nameProblem(const std::string& name) {
  if (learned::isNullLabel(name))
    return "'" + name + "' means no gesture (as a CSV label does); choose another name";
  if (name.size() > 200) return "a gesture name has at most 200 characters";
  for (const char c : name) {
    if (c == ',' || c == '"' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      return "a gesture name holds no comma, quote or control character";
  }
  return "";
}

bool parseWhole(const std::string& text, std::int64_t& value) {
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  return r.ec == std::errc() && r.ptr == text.data() + text.size() && !text.empty();
}

double threadSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

ControlReply reply(bool ok, std::string text) {
  ControlReply r;
  r.ok = ok;
  r.text = std::move(text);
  return r;
}

}  // namespace

// A gesture taught here: its demonstrations, each the rest frames before it then the frames shown.
struct Teacher::Gesture {
  std::uint64_t id = 0;
  std::string name;
  int label = 0;
  bool fromFile = false;              // a gesture of the model file: merged with its template
  learned::GestureTemplate original;  // fromFile: the file's template
  std::vector<std::vector<skeleton::Skeleton>> frames;
  std::vector<std::size_t> context;  // per demonstration, how many of its first frames are rest
  std::size_t handed = 0;            // demonstrations handed to learning so far
  std::size_t learned = 0;           // demonstrations in the set in use
};

// A tracked body: its recent frames, the context of a demonstration that starts.
struct Teacher::Body {
  std::deque<skeleton::Skeleton> recent;
};

class Teacher::Bank : public BodyBank {
 public:
  Bank(Teacher& teacher, std::int64_t body, StreamRecorder* recorder, std::unique_ptr<BodyBank> gestures)
      : teacher_(teacher), body_(body), recorder_(recorder), gestures_(std::move(gestures)) {
    teacher_.entered(body_);
  }
  ~Bank() override { teacher_.left(body_); }
  void frame(const Frame& frame, EventSink& sink) override {
    const std::string label = teacher_.observe(frame);
    if (recorder_ != nullptr) recorder_->write(frame.skeleton, label);
    gestures_->frame(frame, sink);
  }
  void retire(EventSink& sink) override { gestures_->retire(sink); }

 private:
  Teacher& teacher_;
  std::int64_t body_;
  StreamRecorder* recorder_;
  std::unique_ptr<BodyBank> gestures_;
};

Teacher::Teacher(const TeacherOptions& options, const std::shared_ptr<const learned::ModelSet>& models)
    : options_(options), shared_(std::make_shared<SharedModels>(models)) {
  if (options_.demonstrations == 0) throw UsageError("Teacher: demonstrations must be at least 1");
  if (!(options_.contextSeconds >= 0)) throw UsageError("Teacher: contextSeconds must be >= 0");
  if (models) {
    base_ = std::make_shared<learned::ModelSet>(*models);
    learned::TrainOptions& t = options_.training;
    t.features = models->features;
    t.velocityFrames = models->velocityFrames;
    t.framePeriod = models->framePeriod;
    t.decision = models->decision;
  }
  thread_ = std::thread([this] { learnLoop(); });
}

Teacher::~Teacher() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  work_.notify_all();
  thread_.join();
}

BankFactory Teacher::banks(StreamRecorder* recorder, const BankFactory& gestures) {
  const BankFactory follow =
      gestures ? gestures : gestureBanks(std::shared_ptr<const SharedModels>(shared_), options_.mode);
  return [this, recorder, follow](std::int64_t body) -> std::unique_ptr<BodyBank> {
    return std::unique_ptr<BodyBank>(new Bank(*this, body, recorder, follow(body)));
  };
}

void Teacher::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return stopping_ || (queue_.empty() && !learning_); });
}

void Teacher::tell(bool ok, const std::string& text) {
  if (options_.notify) options_.notify(reply(ok, text));
}

ControlReply Teacher::command(const std::string& line) {
  std::vector<std::string> words;
  std::string problem;
  if (!splitWords(line, words, problem)) return reply(false, problem + "; nothing done");
  if (words.empty()) return reply(false, std::string("an empty command; expected ") + kCommands);
  const std::string& verb = words.front();
  try {
    if (verb == "teach") {
      if (words.size() < 2 || words.size() > 3) return reply(false, "usage: teach NAME [BODY]");
      return teach(words);
    }
    if (verb == "done" || verb == "cancel" || verb == "status") {
      if (words.size() != 1) return reply(false, "usage: " + verb + " (no argument)");
      if (verb == "done") return done();
      if (verb == "cancel") return cancel();
      return reply(true, status());
    }
    if (verb == "forget") {
      if (words.size() != 2) return reply(false, "usage: forget NAME");
      return forget(words[1]);
    }
    if (verb == "save") {
      if (words.size() != 2) return reply(false, "usage: save FILE");
      return save(words[1]);
    }
  } catch (const std::exception& e) {
    // A command never takes the stream down: what failed is its reply.
    return reply(false, verb + ": " + e.what());
  }
  return reply(false, "unknown command '" + verb + "'; expected " + kCommands);
}

Teacher::Gesture* Teacher::find(const std::string& name) {
  for (const std::unique_ptr<Gesture>& g : gestures_) {
    if (g->name == name) return g.get();
  }
  return nullptr;
}

int Teacher::newLabel() const {
  int label = 0;
  if (base_) {
    for (const learned::GestureTemplate& g : base_->gestures) label = std::max(label, g.label);
  }
  for (const std::unique_ptr<Gesture>& g : gestures_) label = std::max(label, g->label);
  return label + 1;
}

ControlReply Teacher::teach(const std::vector<std::string>& words) {
  const std::string& name = words[1];
  const std::string problem = nameProblem(name);
  if (!problem.empty()) return reply(false, "teach: " + problem);
  std::lock_guard<std::mutex> lock(mutex_);
  if (teaching_) {
    return reply(false, "already teaching " + teachingName_ + " to body " + std::to_string(teachingBody_) +
                            ": done or cancel first");
  }
  std::int64_t body = 0;
  if (words.size() == 3) {
    if (!parseWhole(words[2], body))
      return reply(false, "teach: BODY must be a whole number, not '" + words[2] + "'");
    if (bodies_.count(body) == 0) {
      std::string tracked;
      for (const std::int64_t b : entries_) tracked += (tracked.empty() ? "" : ", ") + std::to_string(b);
      return reply(false, "body " + words[2] + " is not tracked (" +
                              (tracked.empty() ? std::string("none is") : "tracked: " + tracked) + ")");
    }
  } else {
    if (entries_.empty()) return reply(false, "no body is tracked yet: teach NAME BODY once one is");
    body = entries_.back();
  }
  // A whole number names its label, as in a CSV recording; it must not be another gesture's.
  std::int64_t number = 0;
  if (parseWhole(name, number) && find(name) == nullptr) {
    const auto clash = [&](int label, const std::string& other) { return label == number && other != name; };
    if (base_) {
      for (const learned::GestureTemplate& g : base_->gestures) {
        if (clash(g.label, g.name))
          return reply(
              false, "label " + name + " is '" + g.name + "' already: teach \"" + g.name + "\" to add to it");
      }
    }
  }
  teaching_ = true;
  teachingName_ = name;
  teachingBody_ = body;
  shown_.clear();
  const Body& b = *bodies_.at(body);
  context_.assign(b.recent.begin(), b.recent.end());
  const Gesture* g = find(name);
  const std::size_t pending = g != nullptr ? g->frames.size() - g->handed : 0;
  return reply(true, "teaching " + name + " to body " + std::to_string(body) + ": demonstration " +
                         std::to_string(pending + 1) + " of " + std::to_string(options_.demonstrations));
}

ControlReply Teacher::done() {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!teaching_) return reply(false, "done: nothing is being taught (teach NAME [BODY] first)");
  if (shown_.size() < 2) {
    return reply(false, "done: " + std::to_string(shown_.size()) + " frame of body " +
                            std::to_string(teachingBody_) +
                            " shown so far; a demonstration needs at least 2 "
                            "(go on, or cancel)");
  }
  Gesture* g = find(teachingName_);
  if (g == nullptr) {
    std::unique_ptr<Gesture> made(new Gesture);
    made->id = ++nextId_;
    made->name = teachingName_;
    std::int64_t number = 0;
    made->label = newLabel();
    if (base_) {
      for (const learned::GestureTemplate& t : base_->gestures) {
        if (t.name == teachingName_) {
          made->fromFile = true;
          made->original = t;
          made->label = t.label;
        }
      }
    }
    if (!made->fromFile && parseWhole(teachingName_, number) && number > 0 && number < 1000000) {
      bool used = false;
      for (const std::unique_ptr<Gesture>& o : gestures_) used = used || o->label == number;
      if (!used) made->label = int(number);
    }
    gestures_.push_back(std::move(made));
    g = gestures_.back().get();
  }
  const double first = shown_.front().time, last = shown_.back().time;
  const std::size_t count = shown_.size();
  std::vector<skeleton::Skeleton> frames = std::move(context_);
  g->context.push_back(frames.size());
  frames.insert(frames.end(), shown_.begin(), shown_.end());
  g->frames.push_back(std::move(frames));
  shown_.clear();
  context_.clear();
  teaching_ = false;
  const std::size_t pending = g->frames.size() - g->handed;
  std::string text = g->name + ": demonstration " + std::to_string(pending) + " of " +
                     std::to_string(options_.demonstrations) + " by body " + std::to_string(teachingBody_) +
                     " (" + std::to_string(count) + " frames, " + format::fixed(first, 3) + "-" +
                     format::fixed(last, 3) + " s)";
  if (pending >= options_.demonstrations) {
    g->handed = g->frames.size();
    queue_.push_back(g->name);
    text +=
        "; learning " + g->name + " from " + std::to_string(g->handed) + " demonstrations in the background";
    lock.unlock();
    work_.notify_one();
  }
  return reply(true, text);
}

ControlReply Teacher::cancel() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!teaching_) return reply(false, "cancel: nothing is being taught");
  teaching_ = false;
  const std::string text = "cancelled the demonstration of " + teachingName_ + " by body " +
                           std::to_string(teachingBody_) + " (" + std::to_string(shown_.size()) +
                           " frames dropped)";
  shown_.clear();
  context_.clear();
  return reply(true, text);
}

ControlReply Teacher::forget(const std::string& name) {
  std::shared_ptr<const learned::ModelSet> next;
  std::string text;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    bool known = false;
    for (auto it = gestures_.begin(); it != gestures_.end(); ++it) {
      if ((*it)->name == name) {
        gestures_.erase(it);
        known = true;
        break;
      }
    }
    if (base_) {
      auto& list = base_->gestures;
      const auto it = std::find_if(list.begin(), list.end(),
                                   [&](const learned::GestureTemplate& g) { return g.name == name; });
      if (it != list.end()) {
        list.erase(it);
        // The file's detector was learned for the file's list of gestures.
        base_->detector = learned::Detector();
        known = true;
      }
    }
    const bool shown = teaching_ && teachingName_ == name;
    if (!known && !shown) {
      std::string names;
      if (base_) {
        for (const learned::GestureTemplate& g : base_->gestures)
          names += (names.empty() ? "" : ", ") + g.name;
      }
      for (const std::unique_ptr<Gesture>& g : gestures_) {
        if (!g->fromFile) names += (names.empty() ? "" : ", ") + g->name;
      }
      return reply(false,
                   "forget: no gesture '" + name + "' (known: " + (names.empty() ? "none" : names) + ")");
    }
    if (shown) teaching_ = false;
    queue_.erase(std::remove(queue_.begin(), queue_.end(), name), queue_.end());
    next = compose();
    text = "forgot " + name + (shown ? " (and the demonstration under way)" : "");
    // Under the lock, as learn() publishes: the last set composed is the one published.
    shared_->publish(next);
  }
  return reply(true, text);
}

ControlReply Teacher::save(const std::string& path) {
  const std::shared_ptr<const learned::ModelSet> models = shared_->get();
  if (!models || models->gestures.empty()) return reply(false, "save: no gesture to save yet");
  if (options_.checkSave) {
    try {
      options_.checkSave(path);
    } catch (const UsageError& e) {
      return reply(false, std::string("save: ") + e.what());
    }
  }
  learned::ModelSet copy = *models;
  copy.comments.push_back("taught live: " + std::to_string(copy.gestures.size()) + " gestures");
  try {
    learned::writeModelSet(path, copy);
  } catch (const Error& e) {
    return reply(false, std::string("save: ") + e.what());
  }
  std::string names;
  for (const learned::GestureTemplate& g : copy.gestures) names += (names.empty() ? "" : ", ") + g.name;
  return reply(true,
               "saved " + std::to_string(copy.gestures.size()) + " gestures (" + names + ") to " + path);
}

std::string Teacher::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out = "frames " + std::to_string(frames_) + "; bodies:";
  for (const std::int64_t b : entries_) out += " " + std::to_string(b);
  if (entries_.empty()) out += " none";
  out += "; teaching: ";
  out += teaching_ ? teachingName_ + " to body " + std::to_string(teachingBody_) + " (" +
                         std::to_string(shown_.size()) + " frames)"
                   : std::string("nothing");
  out += "; gestures:";
  const std::shared_ptr<const learned::ModelSet> models = shared_->get();
  std::size_t n = 0;
  if (models) {
    for (const learned::GestureTemplate& g : models->gestures) {
      out += (n++ == 0 ? " " : ", ") + g.name + " (" + std::to_string(g.instances) + " demonstrations)";
    }
  }
  if (n == 0) out += " none";
  for (const std::unique_ptr<Gesture>& g : gestures_) {
    const std::size_t waiting = g->frames.size() - g->learned;
    if (waiting != 0)
      out += "; " + g->name + ": " + std::to_string(waiting) + " demonstrations not learned yet";
  }
  if (learning_ || !queue_.empty()) out += "; learning";
  return out;
}

void Teacher::entered(std::int64_t body) {
  std::lock_guard<std::mutex> lock(mutex_);
  bodies_[body].reset(new Body);
  entries_.push_back(body);
}

void Teacher::left(std::int64_t body) {
  std::string cut;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    bodies_.erase(body);
    entries_.erase(std::remove(entries_.begin(), entries_.end(), body), entries_.end());
    if (teaching_ && teachingBody_ == body) {
      teaching_ = false;
      cut = "body " + std::to_string(body) + " left: the demonstration of " + teachingName_ + " (" +
            std::to_string(shown_.size()) + " frames) is cancelled";
      shown_.clear();
      context_.clear();
    }
  }
  if (!cut.empty()) tell(false, cut);
}

std::string Teacher::observe(const Frame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++frames_;
  if (learning_) ++whileLearning_;
  const std::int64_t body = frame.skeleton.body;
  if (teaching_ && teachingBody_ == body) {
    if (shown_.size() < kMaxShownFrames) shown_.push_back(frame.skeleton);
    return teachingName_;
  }
  const auto it = bodies_.find(body);
  if (it != bodies_.end()) {
    std::deque<skeleton::Skeleton>& recent = it->second->recent;
    recent.push_back(frame.skeleton);
    while (!recent.empty() && (recent.size() > kMaxContextFrames ||
                               recent.front().time < frame.skeleton.time - options_.contextSeconds))
      recent.pop_front();
  }
  return std::string();
}

void Teacher::learnLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (stopping_) break;
    const std::string name = queue_.front();
    queue_.pop_front();
    learning_ = true;
    whileLearning_ = 0;
    lock.unlock();
    if (options_.beforeLearning) options_.beforeLearning();
    learn(name);
    lock.lock();
    learning_ = false;
    idle_.notify_all();
  }
  learning_ = false;
  idle_.notify_all();
}

void Teacher::learn(const std::string& name) {
  const double cpu = threadSeconds();
  const auto wall = std::chrono::steady_clock::now();
  // What to learn from, copied under the lock: every gesture taught here
  // that has demonstrations handed to learning, so that the rest pair
  // leaves out all of them (as hammer-train does over its recordings).
  std::vector<learned::GestureSpec> specs;
  std::vector<std::uint64_t> ids;
  std::vector<std::vector<skeleton::Skeleton>> frames;
  std::vector<std::vector<int>> labels;
  std::size_t demonstrations = 0;
  bool fromFile = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::unique_ptr<Gesture>& g : gestures_) {
      if (g->handed == 0) continue;
      specs.push_back({g->label, g->name, true});
      ids.push_back(g->id);
      if (g->name == name) {
        demonstrations = g->handed;
        fromFile = g->fromFile;
      }
      for (std::size_t d = 0; d < g->handed; ++d) {
        frames.push_back(g->frames[d]);
        std::vector<int> l(g->frames[d].size(), g->label);
        std::fill(l.begin(), l.begin() + std::ptrdiff_t(g->context[d]), 0);
        labels.push_back(std::move(l));
      }
    }
  }
  if (demonstrations == 0) return;  // forgotten meanwhile
  std::shared_ptr<const learned::ModelSet> next;
  try {
    std::vector<learned::Demonstration> demos;
    demos.reserve(frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i)
      demos.push_back(learned::makeDemonstration(std::move(frames[i]), labels[i], options_.training,
                                                 "demonstration " + std::to_string(i + 1)));
    std::vector<const learned::Demonstration*> pointers;
    pointers.reserve(demos.size());
    for (const learned::Demonstration& d : demos) pointers.push_back(&d);
    std::shared_ptr<learned::ModelSet> taught =
        std::make_shared<learned::ModelSet>(learned::train(pointers, specs, options_.training));
    std::lock_guard<std::mutex> lock(mutex_);
    taught_ = taught;
    taughtIds_ = ids;
    for (const std::unique_ptr<Gesture>& g : gestures_) {
      if (std::find(ids.begin(), ids.end(), g->id) != ids.end()) g->learned = g->handed;
    }
    next = compose();
    // Published under the lock, so that a forget() that follows publishes after it.
    shared_->publish(next);
  } catch (const std::exception& e) {
    tell(false, "cannot learn " + name + ": " + e.what());
    return;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
  std::uint64_t meanwhile = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    meanwhile = whileLearning_;
  }
  tell(true, (fromFile ? "added demonstrations to " + name + " (" : "learned " + name + " (") +
                 std::to_string(demonstrations) + " demonstrations) in " + format::fixed(seconds, 3) +
                 " s, " + format::fixed(threadSeconds() - cpu, 3) + " s of CPU, while " +
                 std::to_string(meanwhile) + " frames went on; every body recognises it from its next frame");
}

std::shared_ptr<const learned::ModelSet> Teacher::compose() const {
  if (!base_ && !taught_) return nullptr;
  std::shared_ptr<learned::ModelSet> out;
  if (base_) {
    out = std::make_shared<learned::ModelSet>(*base_);
  } else {
    out = std::make_shared<learned::ModelSet>(*taught_);
    out->gestures.clear();
  }
  bool added = false;
  if (taught_) {
    for (std::size_t i = 0; i < taught_->gestures.size(); ++i) {
      const Gesture* g = nullptr;
      for (const std::unique_ptr<Gesture>& o : gestures_) {
        if (o->id == taughtIds_[i]) g = o.get();
      }
      if (g == nullptr) continue;  // forgotten since it was learned
      if (g->fromFile) {
        for (learned::GestureTemplate& t : out->gestures) {
          if (t.name == g->name) t = learned::mergeTemplates(g->original, taught_->gestures[i]);
        }
      } else {
        out->gestures.push_back(taught_->gestures[i]);
        added = true;
      }
    }
  }
  if (added) out->detector = learned::Detector();
  if (out->gestures.empty()) return nullptr;
  return out;
}

}  // namespace live
}  // namespace HAMMER
