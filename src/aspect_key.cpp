#include <hammer/aspect_key.hpp>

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
  auto entry = AspectRegistry::instance().intern(name);
  id_ = entry.first;
  name_ = entry.second;
}

AspectKey::AspectKey(const char* name) : AspectKey(std::string(name)) {}

namespace detail {

AspectKey aspectKey(std::uint32_t id) { return AspectKey(id, &AspectRegistry::instance().name(id)); }

std::uint32_t findAspectId(const std::string& name) { return AspectRegistry::instance().find(name); }

const std::string& aspectName(std::uint32_t id) { return AspectRegistry::instance().name(id); }

std::uint32_t aspectCount() { return AspectRegistry::instance().count(); }

}  // namespace detail
}  // namespace HAMMER
