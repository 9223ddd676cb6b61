#include <hammer/aspect_key.hpp>

#include <cstddef>
#include <deque>
#include <mutex>
#include <shared_mutex>
#include <unordered_map>

namespace HAMMER {
namespace {

// Process-wide, append-only table of aspect names. Names live in a deque so
// that references handed out stay valid while the table grows.
class AspectRegistry {
 public:
  static AspectRegistry& instance() {
    static AspectRegistry registry;
    return registry;
  }

  std::pair<std::uint32_t, const std::string*> intern(const std::string& name) {
    {
      std::shared_lock<std::shared_mutex> lock(mutex_);
      auto it = ids_.find(name);
      if (it != ids_.end()) return {it->second, &names_[it->second]};
    }
    std::unique_lock<std::shared_mutex> lock(mutex_);
    auto it = ids_.find(name);
    if (it != ids_.end()) return {it->second, &names_[it->second]};
    const auto id = static_cast<std::uint32_t>(names_.size());
    names_.push_back(name);
    ids_.emplace(name, id);
    return {id, &names_.back()};
  }

  std::uint32_t find(const std::string& name) const {
    std::shared_lock<std::shared_mutex> lock(mutex_);
    auto it = ids_.find(name);
    return it == ids_.end() ? detail::kNoAspect : it->second;
  }

  const std::string& name(std::uint32_t id) const {
    std::shared_lock<std::shared_mutex> lock(mutex_);
    return names_.at(id);
  }

  std::uint32_t count() const {
    std::shared_lock<std::shared_mutex> lock(mutex_);
    return static_cast<std::uint32_t>(names_.size());
  }

 private:
  mutable std::shared_mutex mutex_;
  std::deque<std::string> names_;
  std::unordered_map<std::string, std::uint32_t> ids_;
};

}  // namespace

AspectKey::AspectKey(const std::string& name) {
  auto entry = detail::resolveAspect(name, true);
  id_ = entry.first;
  name_ = entry.second;
}

AspectKey::AspectKey(const char* name) : AspectKey(std::string(name)) {}

AspectKey AspectKey::fromId(std::uint32_t id) { return AspectKey(id, &AspectRegistry::instance().name(id)); }

namespace detail {

namespace {
// One thread's memory of which string object named which aspect. Indexed by
// the string's address; an entry answers only if the string still holds the
// interned name (a string may change, or another may reuse the address), so
// a stale entry costs a registry lookup, never a wrong id.
struct NameCacheEntry {
  const std::string* address;
  const std::string* interned;
  std::uint32_t id;
};
constexpr std::size_t kNameCacheSize = 256;
thread_local NameCacheEntry nameCache[kNameCacheSize];

std::size_t cacheSlot(const std::string& name) {
  const auto address = reinterpret_cast<std::uintptr_t>(&name);
  // Fibonacci hashing of the address (a multiplication, not a hash of the name).
  return static_cast<std::size_t>((static_cast<std::uint64_t>(address) * 0x9E3779B97F4A7C15ull) >> 56) %
         kNameCacheSize;
}
}  // namespace

std::pair<std::uint32_t, const std::string*> resolveAspect(const std::string& name, bool intern) {
  NameCacheEntry& entry = nameCache[cacheSlot(name)];
  if (entry.address == &name && *entry.interned == name) return {entry.id, entry.interned};
  std::pair<std::uint32_t, const std::string*> found;
  if (intern) {
    found = AspectRegistry::instance().intern(name);
  } else {
    found.first = AspectRegistry::instance().find(name);
    if (found.first == kNoAspect) return {kNoAspect, nullptr};
    found.second = &AspectRegistry::instance().name(found.first);
  }
  entry = NameCacheEntry{&name, found.second, found.first};
  return found;
}

std::uint32_t findAspectId(const std::string& name) { return AspectRegistry::instance().find(name); }

const std::string& aspectName(std::uint32_t id) { return AspectRegistry::instance().name(id); }

std::uint32_t aspectCount() { return AspectRegistry::instance().count(); }

}  // namespace detail
}  // namespace HAMMER
