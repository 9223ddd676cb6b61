#include <hammer/detail/dictionary.hpp>

#include <algorithm>
#include <atomic>
#include <boost/core/demangle.hpp>
#include <mutex>

namespace HAMMER {
namespace detail {

namespace {
// Ids a thread takes from the process-wide counter at a time: one shared
// atomic operation per this many new layouts instead of one per layout, so
// that threads building dictionaries do not bounce a cache line.
constexpr std::uint64_t kLayoutBlock = std::uint64_t(1) << 16;

// getAny() of an inline value boxes it on demand; getAny() is const and may
// run on several threads at once. Not on the step path of the Core.
std::mutex& boxMutex() {
  static std::mutex mutex;
  return mutex;
}
}  // namespace

std::string typeName(const std::type_info& type) { return boost::core::demangle(type.name()); }

std::uint64_t nextLayoutId() {
  static std::atomic<std::uint64_t> blocks{1};
  thread_local std::uint64_t next = 0;
  thread_local std::uint64_t end = 0;
  if (next == end) {
    next = blocks.fetch_add(kLayoutBlock, std::memory_order_relaxed);
    end = next + kLayoutBlock;
  }
  return next++;
}

Dictionary::Dictionary(const Dictionary& other) : kind_(other.kind_) {
  if (other.base_ == nullptr) {
    slots_ = other.slots_;
    index_ = other.index_;
    return;
  }
  slots_.reserve(other.visible_.size());
  for (std::int32_t pos : other.visible_)
    slots_.push_back(other.base_->slots_[static_cast<std::size_t>(pos)]);
  rebuildIndex();
}

Dictionary& Dictionary::operator=(const Dictionary& other) {
  if (this != &other) {
    Dictionary copy(other);
    *this = std::move(copy);
  }
  return *this;
}

Dictionary::Dictionary(Dictionary&& other) noexcept
    : kind_(other.kind_),
      slots_(std::move(other.slots_)),
      index_(std::move(other.index_)),
      base_(other.base_),
      visible_(std::move(other.visible_)),
      viewIds_(std::move(other.viewIds_)),
      pin_(std::move(other.pin_)) {
  other.base_ = nullptr;
  other.index_.clear();
  other.visible_.clear();
  other.viewIds_.clear();
  other.layout_ = nextLayoutId();
  other.boundLayout_ = 0;
}

Dictionary& Dictionary::operator=(Dictionary&& other) noexcept {
  if (this != &other) {
    kind_ = other.kind_;
    slots_ = std::move(other.slots_);
    index_ = std::move(other.index_);
    base_ = other.base_;
    visible_ = std::move(other.visible_);
    viewIds_ = std::move(other.viewIds_);
    pin_ = std::move(other.pin_);
    other.base_ = nullptr;
    other.index_.clear();
    other.visible_.clear();
    other.viewIds_.clear();
    layout_ = nextLayoutId();
    boundLayout_ = 0;
    other.layout_ = nextLayoutId();
    other.boundLayout_ = 0;
  }
  return *this;
}

Dictionary::~Dictionary() = default;

// A lookup by name on a small dictionary (a pair's view, a prediction)
// compares the name's signature with the few slots' (one load each), and
// the name itself only where they match: no hash, no shared state. It
// starts where the last lookup left off (nextLookup_), which slotNamed()
// has tried already.
const Dictionary::Slot* Dictionary::searchName(const std::string& name) const {
  const std::size_t count = size();
  if (count > kLinearLookupLimit) {
    const std::int32_t pos = position(resolveAspect(name, false).first);
    return pos < 0 ? nullptr : &storage()[static_cast<std::size_t>(pos)];
  }
  const std::uint32_t signature = nameSignature(name);
  std::size_t k = nextLookup_.load(std::memory_order_relaxed);
  for (std::size_t tried = 0; tried < count; ++tried, ++k) {
    if (k >= count) k = 0;
    const Slot& slot = slotAt(k);
    if (slot.signature == signature && sameName(*slot.name, name)) {
      nextLookup_.store(static_cast<std::uint32_t>(k + 1 == count ? 0 : k + 1), std::memory_order_relaxed);
      return &slot;
    }
  }
  return nullptr;
}

std::uint32_t Dictionary::idOf(const std::string& name) const {
  const Slot* slot = slotNamed(name);
  return slot != nullptr ? slot->id : kNoAspect;
}

// A put() by name: a recycled dictionary is usually refilled with the names
// it held before, in the same order (a model's prediction, step after step),
// so the name its next slot held is tried first; then the names held now;
// then the process-wide registry (through the per-thread address cache).
std::pair<std::uint32_t, const std::string*> Dictionary::resolveForPut(const std::string& name) const {
  if (base_ == nullptr) {
    const std::size_t next = slots_.size();
    if (next < hints_.size() && sameName(*hints_[next].second, name)) return hints_[next];
    if (next <= kLinearLookupLimit) {
      const std::uint32_t signature = nameSignature(name);
      for (const Slot& slot : slots_)
        if (slot.signature == signature && sameName(*slot.name, name)) return {slot.id, slot.name};
    }
  }
  return resolveAspect(name, true);
}

StringVector Dictionary::names() const {
  StringVector result;
  result.reserve(size());
  if (base_ == nullptr) {
    for (const Slot& slot : slots_) result.push_back(*slot.name);
  } else {
    for (std::int32_t pos : visible_) result.push_back(*base_->slots_[static_cast<std::size_t>(pos)].name);
  }
  return result;
}

std::vector<AspectKey> Dictionary::keys() const {
  std::vector<AspectKey> result;
  result.reserve(size());
  if (base_ == nullptr) {
    for (const Slot& slot : slots_) result.push_back(aspectKey(slot.id));
  } else {
    for (std::int32_t pos : visible_)
      result.push_back(aspectKey(base_->slots_[static_cast<std::size_t>(pos)].id));
  }
  return result;
}

const boost::any& Dictionary::getAny(const std::string& name) const {
  const std::int32_t pos = position(idOf(name));
  if (pos < 0) throwMissing(name);
  return boxed(storage()[static_cast<std::size_t>(pos)]);
}

const boost::any& Dictionary::getAny(const AspectKey& key) const {
  const std::int32_t pos = position(key.id());
  if (pos < 0) throwMissing(key.name());
  return boxed(storage()[static_cast<std::size_t>(pos)]);
}

const boost::any& Dictionary::boxed(const Slot& slot) {
  if (slot.ops == nullptr) return slot.value;
  std::lock_guard<std::mutex> lock(boxMutex());
  if (slot.value.empty()) slot.value = slot.ops->box(slot.buffer);
  return slot.value;
}

const std::type_info& Dictionary::typeOf(const std::string& name) const {
  const std::int32_t pos = position(idOf(name));
  if (pos < 0) throwMissing(name);
  return *storage()[static_cast<std::size_t>(pos)].type;
}

void Dictionary::putAny(const AspectKey& key, const boost::any& value) {
  Slot& slot = slotFor(key);
  boost::any copy(value);
  slot.reset();
  slot.value = std::move(copy);
  slot.type = &slot.value.type();
}

bool Dictionary::erase(const std::string& name) {
  const std::uint32_t id = idOf(name);
  return id != kNoAspect && erase(aspectKey(id));
}

bool Dictionary::erase(const AspectKey& key) {
  materialize();
  const std::int32_t pos = position(key.id());
  if (pos < 0) return false;
  slots_.erase(slots_.begin() + pos);
  rebuildIndex();
  layout_ = nextLayoutId();
  return true;
}

void Dictionary::clear() {
  materialize();
  forgetSlots();
  layout_ = nextLayoutId();
}

// Only the entries of held ids are ever set: clearing those empties the
// index without giving up (or refilling) its capacity.
void Dictionary::forgetSlots() noexcept {
  for (const Slot& slot : slots_) index_[slot.id] = -1;
  slots_.clear();
}

void Dictionary::recycle() noexcept {
  if (base_ != nullptr) {
    for (std::uint32_t id : viewIds_) index_[id] = -1;
    base_ = nullptr;
  }
  visible_.clear();
  viewIds_.clear();
  pin_.reset();
  hints_.clear();
  try {
    for (const Slot& slot : slots_) hints_.emplace_back(slot.id, slot.name);
  } catch (...) {
    hints_.clear();  // only a hint: without it, names go through the registry
  }
  forgetSlots();
  layout_ = nextLayoutId();
  boundLayout_ = 0;
}

Dictionary::Slot& Dictionary::slotFor(std::uint32_t id, const std::string* name) {
  materialize();
  if (id < index_.size() && index_[id] >= 0) return slots_[static_cast<std::size_t>(index_[id])];
  if (id >= index_.size()) index_.resize(id + 1, -1);
  index_[id] = static_cast<std::int32_t>(slots_.size());
  // Appending moves no slot: a view bound to this dictionary when its
  // binding was complete still finds its aspects where they were, so the
  // layout stays (erase() and clear() renew it).
  slots_.emplace_back(id, name);
  return slots_.back();
}

void Dictionary::materialize() {
  if (base_ == nullptr) return;
  Dictionary copy(*this);
  *this = std::move(copy);
}

void Dictionary::rebuildIndex() {
  index_.clear();
  std::uint32_t maxId = 0;
  for (const Slot& slot : slots_) maxId = std::max(maxId, slot.id);
  if (!slots_.empty()) index_.assign(maxId + 1, -1);
  for (std::size_t i = 0; i < slots_.size(); ++i) index_[slots_[i].id] = static_cast<std::int32_t>(i);
}

std::uint32_t Dictionary::bindView(const Dictionary& source, const std::vector<std::uint32_t>& ids) {
  const Dictionary* base = source.base_ != nullptr ? source.base_ : &source;
  // The Core rebinds each of its views to the same ids every step. When the
  // last binding was to those ids and complete, index_ already holds -1 for
  // every other id: at most the positions changed.
  if (base_ != nullptr && visible_.size() == ids.size() && viewIds_ == ids) {
    // The same owning dictionary with an unchanged layout (a recycled
    // prediction): not even the positions changed.
    if (source.base_ == nullptr && source.layout_ == boundLayout_) {
      if (pin_) pin_.reset();
      return kNoAspect;
    }
    bool complete = true;
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const std::int32_t pos = source.position(ids[k]);
      index_[ids[k]] = pos;
      visible_[k] = pos;
      complete = complete && pos >= 0;
    }
    // layout_ of a view is never consulted (only an owning source's is),
    // so it is not renewed here: a shared counter touched by every pair of
    // every step would be a cache line bounced between the pool's threads.
    if (complete) {
      base_ = base;
      boundLayout_ = source.base_ == nullptr ? source.layout_ : 0;
      if (pin_) pin_.reset();
      return kNoAspect;
    }
    // An id is missing: the general path below rebuilds visible_ without it.
  }
  // Only the entries of the bound ids are ever set, so clearing those forgets
  // the previous binding; every vector keeps its capacity, so rebinding a
  // view to a State of the same layout allocates nothing. An owning
  // dictionary that becomes a view changes layout; views bound to it notice.
  if (base_ == nullptr) layout_ = nextLayoutId();
  boundLayout_ = 0;
  for (std::uint32_t id : viewIds_) index_[id] = -1;
  viewIds_.assign(ids.begin(), ids.end());
  visible_.reserve(ids.size());
  std::uint32_t maxId = 0;
  for (std::uint32_t id : ids) maxId = std::max(maxId, id);
  if (index_.size() <= maxId) index_.resize(maxId + 1, -1);
  if (base_ == nullptr) forgetSlots();
  visible_.clear();
  pin_.reset();
  base_ = base;
  std::uint32_t missing = kNoAspect;
  for (std::uint32_t id : ids) {
    const std::int32_t pos = source.position(id);
    index_[id] = pos;
    if (pos >= 0) {
      visible_.push_back(pos);
    } else if (missing == kNoAspect) {
      missing = id;
    }
  }
  if (missing == kNoAspect && source.base_ == nullptr) boundLayout_ = source.layout_;
  return missing;
}

void Dictionary::throwMissing(const std::string& name) const { throw MissingAspectError(name, kind_); }

void Dictionary::throwType(const Slot& slot, const std::type_info& requested) const {
  throw AspectTypeError(*slot.name, typeName(*slot.type), typeName(requested));
}

}  // namespace detail
}  // namespace HAMMER
