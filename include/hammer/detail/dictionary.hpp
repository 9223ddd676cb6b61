#pragma once

/** @file
 * The storage shared by State and Signals (internal; use <hammer/state.hpp>).
 */

#include <atomic>
#include <boost/any.hpp>
#include <boost/shared_ptr.hpp>
#include <cstddef>
#include <cstdint>
#include <new>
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

struct DictionaryRecycling;
struct ViewAccess;

/** Demangled name of a type, e.g. "std::vector<double>". */
std::string typeName(const std::type_info& type);

/**
 * A process-wide unique, non-zero id for a new dictionary layout (internal).
 * Each thread draws from its own block of ids, so that threads building
 * dictionaries at the same time never share a counter.
 */
std::uint64_t nextLayoutId();

/**
 * How a value of type V is copied, moved and destroyed when it is stored
 * inside a slot rather than in a boost::any (internal).
 */
struct InlineOps {
  void (*copy)(void* to, const void* from);
  void (*move)(void* to, void* from) noexcept;
  void (*destroy)(void* value) noexcept;
  boost::any (*box)(const void* value);
};

/** Bytes of a slot's inline storage: enough for a double, a pair of them, a small struct. */
constexpr std::size_t kInlineSize = 16;

/** True if a V lives inside a slot (small, and moved without throwing). */
template <class V>
constexpr bool storedInline() {
  return sizeof(V) <= kInlineSize && alignof(V) <= alignof(double) &&
         std::is_nothrow_move_constructible<V>::value && std::is_nothrow_destructible<V>::value;
}

template <class V>
struct InlineOpsOf {
  static void copy(void* to, const void* from) { ::new (to) V(*static_cast<const V*>(from)); }
  static void move(void* to, void* from) noexcept { ::new (to) V(std::move(*static_cast<V*>(from))); }
  static void destroy(void* value) noexcept { static_cast<V*>(value)->~V(); }
  static boost::any box(const void* value) { return boost::any(*static_cast<const V*>(value)); }
  static constexpr InlineOps ops{&copy, &move, &destroy, &box};
};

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
 *
 * Small values (a double, a struct of two) are stored inside the slot
 * itself, so that putting one allocates nothing; larger ones live in a
 * boost::any. Either way a value behaves as boost::any holds it: any
 * copyable type, copied in and out, type-checked on every get.
 */
class Dictionary {
 public:
  /** True if the dictionary holds @p name. */
  bool has(const std::string& name) const { return slotNamed(name) != nullptr; }
  bool has(const AspectKey& key) const { return position(key.id()) >= 0; }
  bool has(const char* name) const { return position(resolveAspect(name, false).first) >= 0; }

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
    return valueOf<T>(slotNamed(name), name);
  }
  template <class T>
  const T& get(const AspectKey& key) const {
    return getAt<T>(position(key.id()), key.name());
  }
  /** get<T>("x") with a string literal: resolved by the literal's address, no std::string built. */
  template <class T>
  const T& get(const char* name) const {
    return getAt<T>(position(resolveAspect(name, false).first), name);
  }

  /** Pointer to the value of @p name, or nullptr if missing or of another type. Never throws. */
  template <class T>
  const T* find(const std::string& name) const noexcept {
    return findIn<T>(slotNamed(name));
  }
  template <class T>
  const T* find(const AspectKey& key) const noexcept {
    return findAt<T>(position(key.id()));
  }
  template <class T>
  const T* find(const char* name) const {
    return findAt<T>(position(resolveAspect(name, false).first));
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
  void put(const AspectKey& key, const T& value) {
    typedef typename std::decay<T>::type V;
    // Refilling an owning dictionary (a recycled prediction) finds the slot
    // inline; slotFor() is called only to add a slot or to materialize a view.
    const std::int32_t pos = base_ == nullptr ? position(key.id()) : -1;
    Slot& slot = pos >= 0 ? slots_[static_cast<std::size_t>(pos)] : slotFor(key);
    storeIn<V>(slot, value);
  }
  /** Stores @p value under @p name; resolves the name once per string object (see resolveAspect). */
  template <class T>
  void put(const std::string& name, const T& value) {
    typedef typename std::decay<T>::type V;
    const std::pair<std::uint32_t, const std::string*> aspect = resolveForPut(name);
    const std::int32_t pos = base_ == nullptr ? position(aspect.first) : -1;
    Slot& slot = pos >= 0 ? slots_[static_cast<std::size_t>(pos)] : slotFor(aspect.first, aspect.second);
    storeIn<V>(slot, value);
  }
  /** put("x", value) with a string literal: resolved by the literal's address. */
  template <class T>
  void put(const char* name, const T& value) {
    typedef typename std::decay<T>::type V;
    const std::pair<std::uint32_t, const std::string*> aspect = resolveAspect(name, true);
    const std::int32_t pos = base_ == nullptr ? position(aspect.first) : -1;
    Slot& slot = pos >= 0 ? slots_[static_cast<std::size_t>(pos)] : slotFor(aspect.first, aspect.second);
    storeIn<V>(slot, value);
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
  friend struct DictionaryRecycling;

  /** Empties the dictionary for reuse, keeping the capacity of its storage, and makes it owning. */
  void recycle() noexcept;
  // The view machinery is the Core's: reached through detail::ViewAccess.
  friend struct ViewAccess;

  /** Below this many aspects a lookup by name compares names directly. */
  static constexpr std::size_t kLinearLookupLimit = 8;

  /** Position of @p id in storage(), or -1. */
  std::int32_t position(std::uint32_t id) const { return id < index_.size() ? index_[id] : -1; }
  /**
   * Makes this dictionary a view of @p source restricted to @p ids. The view
   * stays valid while @p source is alive and unchanged; pin() ties their
   * lifetimes together.
   * @return the first id that @p source lacks, or kNoAspect if it holds all.
   */
  std::uint32_t bindView(const Dictionary& source, const std::vector<std::uint32_t>& ids);
  /**
   * Address of the value of @p id if its type is exactly @p type as cached
   * by put(), else nullptr: the caller then asks get<T>(), which checks
   * fully (used by the Core to bind typed pairs).
   */
  const void* valueIf(std::uint32_t id, const std::type_info& type) const noexcept {
    const std::int32_t pos = position(id);
    if (pos < 0) return nullptr;
    const Slot& slot = storage()[static_cast<std::size_t>(pos)];
    return slot.type == &type ? slot.data : nullptr;
  }
  /** Keeps @p owner (the source of this view) alive as long as this view. */
  void pin(const boost::shared_ptr<const void>& owner) { pin_ = owner; }
  /** True if this dictionary is a view of another one. */
  bool isView() const { return base_ != nullptr; }

  /**
   * The length and last three characters of a name in 32 bits: names of one
   * family ("angle3", "angle7") differ at the end, so comparing signatures
   * rejects a slot with one load from the slot itself, without reaching
   * the name's characters.
   */
  static std::uint32_t nameSignature(const std::string& name) noexcept {
    const std::size_t size = name.size();
    const unsigned char* end = reinterpret_cast<const unsigned char*>(name.data()) + size;
    std::uint32_t signature = static_cast<std::uint32_t>(size & 0xffu) << 24;
    if (size > 0) signature |= end[-1];
    if (size > 1) signature |= static_cast<std::uint32_t>(end[-2]) << 8;
    if (size > 2) signature |= static_cast<std::uint32_t>(end[-3]) << 16;
    return signature;
  }

  struct Slot {
    Slot(std::uint32_t i, const std::string* n) : id(i), signature(nameSignature(*n)), name(n) {}
    Slot(const Slot& other) : id(other.id), signature(other.signature), name(other.name) { copyValue(other); }
    Slot(Slot&& other) noexcept : id(other.id), signature(other.signature), name(other.name) {
      moveValue(other);
    }
    Slot& operator=(const Slot& other) {
      if (this != &other) {
        Slot copy(other);
        *this = std::move(copy);
      }
      return *this;
    }
    Slot& operator=(Slot&& other) noexcept {
      if (this != &other) {
        reset();
        id = other.id;
        signature = other.signature;
        name = other.name;
        moveValue(other);
      }
      return *this;
    }
    ~Slot() { reset(); }

    /** Destroys the value; the slot then holds nothing. */
    void reset() noexcept {
      if (ops != nullptr) ops->destroy(buffer);
      ops = nullptr;
      value = boost::any();
      type = nullptr;
      data = nullptr;
    }
    void copyValue(const Slot& other) {
      type = other.type;
      if (other.ops != nullptr) {
        other.ops->copy(buffer, other.buffer);
        ops = other.ops;
        data = buffer;
      } else {
        value = other.value;  // the address of a boost::any copy is found again on first get
      }
    }
    void moveValue(Slot& other) noexcept {
      type = other.type;
      if (other.ops != nullptr) {
        other.ops->move(buffer, other.buffer);
        ops = other.ops;
        data = buffer;
      } else {
        value = std::move(other.value);
        data = other.data;  // the moved boost::any keeps its heap block
        other.data = nullptr;
      }
    }

    std::uint32_t id;
    std::uint32_t signature;  // nameSignature(*name): a lookup by name compares it first
    const std::string* name;
    // The value when it is not stored inline; for an inline value, a boxed
    // copy made on demand by getAny() (under a lock: getAny is const).
    mutable boost::any value;
    const std::type_info* type = nullptr;  // type of the value, nullptr if none
    void* data = nullptr;                  // address of the held value, or nullptr if unknown
    const InlineOps* ops = nullptr;        // non-null if the value lives in buffer
    alignas(double) unsigned char buffer[kInlineSize];
  };

  template <class V>
  static void storeIn(Slot& slot, const V& value) {
    if (slot.type == &typeid(V) && slot.data != nullptr) {
      *static_cast<V*>(slot.data) = value;
      // A boxed copy made by getAny() would now be stale.
      if (slot.ops != nullptr && !slot.value.empty()) slot.value = boost::any();
      return;
    }
    storeNew<V>(slot, value, std::integral_constant<bool, storedInline<V>()>());
  }
  template <class V>
  static void storeNew(Slot& slot, const V& value, std::true_type /*inline*/) {
    slot.reset();
    ::new (static_cast<void*>(slot.buffer)) V(value);
    slot.ops = &InlineOpsOf<V>::ops;
    slot.type = &typeid(V);
    slot.data = slot.buffer;
  }
  template <class V>
  static void storeNew(Slot& slot, const V& value, std::false_type /*boxed*/) {
    boost::any boxed{V(value)};
    slot.reset();
    slot.value = std::move(boxed);
    slot.type = &typeid(V);
    slot.data = boost::any_cast<V>(&slot.value);
  }

  const std::vector<Slot>& storage() const { return base_ != nullptr ? base_->slots_ : slots_; }
  std::uint32_t idOf(const std::string& name) const;
  /**
   * The slot of @p name, or nullptr. Inline, the first try: the slot after
   * the one the last lookup found (nextLookup_, wrapping round); then the
   * search.
   */
  const Slot* slotNamed(const std::string& name) const {
    const std::size_t count = size();
    const std::uint32_t k = nextLookup_.load(std::memory_order_relaxed);
    if (k < count && count <= kLinearLookupLimit) {
      const Slot& slot = slotAt(k);
      if (slot.signature == nameSignature(name) && sameName(*slot.name, name)) {
        // After the last, the first: next step's reads start again there.
        nextLookup_.store(k + 1 == count ? 0 : k + 1, std::memory_order_relaxed);
        return &slot;
      }
    }
    return searchName(name);
  }
  const Slot* searchName(const std::string& name) const;
  /**
   * Equality of two aspect names, short ones compared inline (a call to
   * memcmp costs more than comparing the dozen bytes of a typical name),
   * from the last character: names of one family ("angle3", "angle7")
   * share a prefix and differ at the end.
   */
  static bool sameName(const std::string& a, const std::string& b) noexcept {
    const std::size_t length = a.size();
    if (length != b.size()) return false;
    if (length > 16) return a == b;
    const char* x = a.data();
    const char* y = b.data();
    for (std::size_t i = length; i > 0; --i)
      if (x[i - 1] != y[i - 1]) return false;
    return true;
  }
  const Slot& slotAt(std::size_t k) const {
    return base_ != nullptr ? base_->slots_[static_cast<std::size_t>(visible_[k])] : slots_[k];
  }
  std::pair<std::uint32_t, const std::string*> resolveForPut(const std::string& name) const;
  Slot& slotFor(const AspectKey& key) { return slotFor(key.id(), &key.name()); }
  Slot& slotFor(std::uint32_t id, const std::string* name);
  void forgetSlots() noexcept;
  void materialize();
  void rebuildIndex();
  static const boost::any& boxed(const Slot& slot);
  [[noreturn]] void throwMissing(const std::string& name) const;
  [[noreturn]] void throwType(const Slot& slot, const std::type_info& requested) const;

  template <class T, class Name>
  const T& getAt(std::int32_t pos, const Name& name) const {
    return valueOf<T>(pos < 0 ? nullptr : &storage()[static_cast<std::size_t>(pos)], name);
  }
  template <class T, class Name>
  const T& valueOf(const Slot* slot, const Name& name) const {
    if (slot == nullptr) throwMissing(name);
    if (slot->type == &typeid(T) && slot->data != nullptr) return *static_cast<const T*>(slot->data);
    const T* value = slowFind<T>(*slot);
    if (value == nullptr) throwType(*slot, typeid(T));
    return *value;
  }
  // The type_info of another shared library may sit at another address:
  // compare by value before giving up.
  template <class T>
  static const T* slowFind(const Slot& slot) noexcept {
    if (slot.ops != nullptr)
      return slot.type != nullptr && *slot.type == typeid(T) ? static_cast<const T*>(slot.data) : nullptr;
    return boost::any_cast<T>(&slot.value);
  }
  template <class T>
  const T* findAt(std::int32_t pos) const noexcept {
    return findIn<T>(pos < 0 ? nullptr : &storage()[static_cast<std::size_t>(pos)]);
  }
  template <class T>
  static const T* findIn(const Slot* slot) noexcept {
    if (slot == nullptr) return nullptr;
    if (slot->type == &typeid(T) && slot->data != nullptr) return static_cast<const T*>(slot->data);
    return slowFind<T>(*slot);
  }

  const char* kind_;
  std::vector<Slot> slots_;             // owned values (empty for a view)
  std::vector<std::int32_t> index_;     // aspect id -> position in storage(), -1 if absent
  const Dictionary* base_ = nullptr;    // for a view: the dictionary that owns the slots
  std::vector<std::int32_t> visible_;   // for a view: positions in base_->slots_, in order
  std::vector<std::uint32_t> viewIds_;  // for a view: the ids it was bound to
  boost::shared_ptr<const void> pin_;   // for a retained view: keeps the source alive
  // For a recycled dictionary: the ids and names it held, in order (see resolveForPut).
  std::vector<std::pair<std::uint32_t, const std::string*>> hints_;
  // Which aspect sits at which position. Renewed whenever that can change
  // (and for every new or assigned dictionary), so an unchanged id means the
  // same dictionary with the same positions.
  std::uint64_t layout_ = nextLayoutId();
  std::uint64_t boundLayout_ = 0;  // for a view: layout_ of the owning source when bound
  // A small dictionary's position (in names() order) that the next lookup
  // by name tries first: one after the last one found. Models read their
  // aspects in the same order step after step (the order they subscribed
  // in, which is a view's order), so the first try usually matches and the
  // search takes no mispredicted branch. Only a hint, checked against the
  // name; relaxed, since concurrent readers of one State may each move it.
  mutable std::atomic<std::uint32_t> nextLookup_{0};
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
  static const void* valueIf(const Dictionary& dictionary, std::uint32_t id,
                             const std::type_info& type) noexcept {
    return dictionary.valueIf(id, type);
  }
};

}  // namespace detail
}  // namespace HAMMER
