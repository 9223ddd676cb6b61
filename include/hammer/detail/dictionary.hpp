#pragma once

/** @file
 * The storage shared by State and Signals (internal; use <hammer/state.hpp>).
 */

#include <boost/any.hpp>
#include <boost/shared_ptr.hpp>
#include <cstdint>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include <hammer/aspect_key.hpp>
#include <hammer/errors.hpp>
#include <hammer/string_vector.hpp>

namespace HAMMER {
namespace detail {

struct ViewAccess;

/** Demangled name of a type, e.g. "std::vector<double>". */
std::string typeName(const std::type_info& type);

/** A process-wide unique, non-zero id for a new dictionary layout (internal). */
std::uint64_t nextLayoutId();

/**
 * A string-keyed dictionary of values of any copyable type.
 *
 * Values live in a flat array of slots; an index from aspect id to slot
 * makes keyed access O(1). A dictionary is either *owning* (it holds its
 * slots) or a *view*: it exposes a chosen subset of another dictionary's
 * slots without copying them. The Core builds a view per pair so that each
 * pair sees exactly its subscribed aspects at the cost of a few integer
 * writes per step.
 *
 * Each slot caches the type_info and address of its value so that get<T>
 * is a pointer comparison and a load in the common case; boost::any does
 * the full check when the cache cannot answer (values copied from another
 * dictionary, types from another shared library).
 */
class Dictionary {
 public:
  /** True if the dictionary holds @p name. */
  bool has(const std::string& name) const { return position(idOf(name)) >= 0; }
  bool has(const AspectKey& key) const { return position(key.id()) >= 0; }

  /** Number of aspects held (visible, for a view). */
  std::size_t size() const { return base_ != nullptr ? visible_.size() : slots_.size(); }
  bool empty() const { return size() == 0; }

  /** Names of the aspects held, in insertion (for a view: subscription) order. */
  StringVector names() const;
  /** Keys of the aspects held, in the same order as names(). */
  std::vector<AspectKey> keys() const;

  /**
   * The value of @p name.
   * @throws MissingAspectError if the dictionary does not hold @p name
   * @throws AspectTypeError if it holds a value of another type than T
   */
  template <class T>
  const T& get(const std::string& name) const {
    return getAt<T>(position(idOf(name)), name);
  }
  template <class T>
  const T& get(const AspectKey& key) const {
    return getAt<T>(position(key.id()), key.name());
  }

  /** Pointer to the value of @p name, or nullptr if missing or of another type. Never throws. */
  template <class T>
  const T* find(const std::string& name) const noexcept {
    return findAt<T>(position(idOf(name)));
  }
  template <class T>
  const T* find(const AspectKey& key) const noexcept {
    return findAt<T>(position(key.id()));
  }

  /** The type-erased value of @p name. @throws MissingAspectError */
  const boost::any& getAny(const std::string& name) const;
  const boost::any& getAny(const AspectKey& key) const;

  /** Type of the value held under @p name. @throws MissingAspectError */
  const std::type_info& typeOf(const std::string& name) const;

  /**
   * Stores @p value under @p name, replacing what was there. Storing a value
   * of the same type as the one held assigns in place and allocates nothing,
   * so a recycled dictionary costs no allocation per step.
   */
  template <class T>
  void put(const std::string& name, const T& value) {
    put(AspectKey(name), value);
  }
  template <class T>
  void put(const AspectKey& key, const T& value) {
    typedef typename std::decay<T>::type V;
    // Refilling an owning dictionary (a recycled prediction) finds the slot
    // inline; slotFor() is called only to add a slot or to materialize a view.
    const std::int32_t pos = base_ == nullptr ? position(key.id()) : -1;
    Slot& slot = pos >= 0 ? slots_[static_cast<std::size_t>(pos)] : slotFor(key);
    if (slot.type == &typeid(V) && slot.data != nullptr) {
      *static_cast<V*>(slot.data) = value;
      return;
    }
    slot.value = V(value);
    slot.type = &typeid(V);
    slot.data = boost::any_cast<V>(&slot.value);
  }
  /** Stores an already type-erased value. */
  void putAny(const AspectKey& key, const boost::any& value);
  void putAny(const std::string& name, const boost::any& value) { putAny(AspectKey(name), value); }

  /** Removes @p name; returns false if it was not held. */
  bool erase(const std::string& name);
  bool erase(const AspectKey& key);
  /** Removes every aspect. Capacity is kept. */
  void clear();

 protected:
  explicit Dictionary(const char* kind) : kind_(kind) {}
  /** Copies are always owning, even when @p other is a view. */
  Dictionary(const Dictionary& other);
  Dictionary& operator=(const Dictionary& other);
  Dictionary(Dictionary&& other) noexcept;
  Dictionary& operator=(Dictionary&& other) noexcept;
  ~Dictionary();

 private:
  // The view machinery is the Core's: reached through detail::ViewAccess.
  friend struct ViewAccess;

  /** Position of @p id in storage(), or -1. */
  std::int32_t position(std::uint32_t id) const { return id < index_.size() ? index_[id] : -1; }
  /**
   * Makes this dictionary a view of @p source restricted to @p ids. The view
   * stays valid while @p source is alive and unchanged; pin() ties their
   * lifetimes together.
   * @return the first id that @p source lacks, or kNoAspect if it holds all.
   */
  std::uint32_t bindView(const Dictionary& source, const std::vector<std::uint32_t>& ids);
  /** Keeps @p owner (the source of this view) alive as long as this view. */
  void pin(const boost::shared_ptr<const void>& owner) { pin_ = owner; }
  /** True if this dictionary is a view of another one. */
  bool isView() const { return base_ != nullptr; }

  struct Slot {
    Slot(std::uint32_t i, const std::string* n) : id(i), name(n) {}
    Slot(const Slot& other)
        : id(other.id), name(other.name), value(other.value), type(other.type), data(nullptr) {}
    Slot(Slot&& other) noexcept
        : id(other.id), name(other.name), value(std::move(other.value)), type(other.type), data(other.data) {}
    Slot& operator=(const Slot& other) {
      if (this != &other) {
        id = other.id;
        name = other.name;
        value = other.value;
        type = other.type;
        data = nullptr;
      }
      return *this;
    }
    Slot& operator=(Slot&& other) noexcept {
      id = other.id;
      name = other.name;
      value = std::move(other.value);
      type = other.type;
      data = other.data;
      return *this;
    }
    ~Slot() = default;

    std::uint32_t id;
    const std::string* name;
    boost::any value;
    const std::type_info* type = nullptr;  // type of value
    void* data = nullptr;                  // address of the held value, or nullptr if unknown
  };

  const std::vector<Slot>& storage() const { return base_ != nullptr ? base_->slots_ : slots_; }
  std::uint32_t idOf(const std::string& name) const;
  Slot& slotFor(const AspectKey& key);
  void materialize();
  void rebuildIndex();
  [[noreturn]] void throwMissing(const std::string& name) const;
  [[noreturn]] void throwType(const Slot& slot, const std::type_info& requested) const;

  template <class T>
  const T& getAt(std::int32_t pos, const std::string& name) const {
    if (pos < 0) throwMissing(name);
    const Slot& slot = storage()[static_cast<std::size_t>(pos)];
    if (slot.type == &typeid(T) && slot.data != nullptr) return *static_cast<const T*>(slot.data);
    const T* value = boost::any_cast<T>(&slot.value);
    if (value == nullptr) throwType(slot, typeid(T));
    return *value;
  }
  template <class T>
  const T* findAt(std::int32_t pos) const noexcept {
    if (pos < 0) return nullptr;
    const Slot& slot = storage()[static_cast<std::size_t>(pos)];
    if (slot.type == &typeid(T) && slot.data != nullptr) return static_cast<const T*>(slot.data);
    return boost::any_cast<T>(&slot.value);
  }

  const char* kind_;
  std::vector<Slot> slots_;             // owned values (empty for a view)
  std::vector<std::int32_t> index_;     // aspect id -> position in storage(), -1 if absent
  const Dictionary* base_ = nullptr;    // for a view: the dictionary that owns the slots
  std::vector<std::int32_t> visible_;   // for a view: positions in base_->slots_, in order
  std::vector<std::uint32_t> viewIds_;  // for a view: the ids it was bound to
  boost::shared_ptr<const void> pin_;   // for a retained view: keeps the source alive
  // Which aspect sits at which position. Renewed from a process-wide counter
  // whenever that can change (and for every new or assigned dictionary), so
  // an unchanged id means the same dictionary with the same positions.
  std::uint64_t layout_ = nextLayoutId();
  std::uint64_t boundLayout_ = 0;  // for a view: layout_ of the owning source when bound
};

/**
 * What the Core does with State and Signals that users never do: restrict a
 * dictionary to a pair's subscriptions without copying (a view), tie a kept
 * view to its source, find an aspect's position. Internal to HAMMER (the
 * Core, its tests and fuzzers); not part of the public API.
 */
struct ViewAccess {
  static std::int32_t position(const Dictionary& dictionary, std::uint32_t id) {
    return dictionary.position(id);
  }
  static std::uint32_t bindView(Dictionary& view, const Dictionary& source,
                                const std::vector<std::uint32_t>& ids) {
    return view.bindView(source, ids);
  }
  static void pin(Dictionary& view, const boost::shared_ptr<const void>& owner) { view.pin(owner); }
  static bool isView(const Dictionary& dictionary) { return dictionary.isView(); }
};

}  // namespace detail
}  // namespace HAMMER
