#include <hammer/state.hpp>

#include <cstddef>
#include <new>
#include <vector>

namespace HAMMER {
namespace detail {

/**
 * Released States and Signals, and the shared_ptr control blocks that held
 * them, kept by the thread that released them for the next make() on that
 * thread. A model that makes a new State every step (the paper's way of
 * writing one) then reuses last step's, values cleared and capacity kept,
 * as soon as nobody holds it any more: the Core released it, no model kept
 * a KPtr to it. An object somebody still holds is never reused; its control
 * block is only reused once no weak_ptr refers to it either.
 *
 * Thread safety: one per thread (thread_local); an object released on
 * another thread than the one that made it joins the releasing thread's
 * store. The shared_ptr's reference count orders the last reader's accesses
 * before the release, so the reuse cannot race with them.
 */
template <class D>
class Recycler {
 public:
  /** This thread's recycler, or nullptr while (or after) the thread's recycler is destroyed. */
  static Recycler* local() {
    if (gone_) return nullptr;
    thread_local Recycler recycler;
    return &recycler;
  }

  D* take() {
    if (objects_.empty()) return nullptr;
    D* object = objects_.back();
    objects_.pop_back();
    return object;
  }
  bool give(D* object) {
    if (objects_.size() == objects_.capacity()) return false;
    objects_.push_back(object);
    return true;
  }
  void* takeBlock(std::size_t size) {
    if (size != blockSize_ || blocks_.empty()) return nullptr;
    void* block = blocks_.back();
    blocks_.pop_back();
    return block;
  }
  bool giveBlock(void* block, std::size_t size) {
    if (blockSize_ == 0) blockSize_ = size;
    if (size != blockSize_ || blocks_.size() == blocks_.capacity()) return false;
    blocks_.push_back(block);
    return true;
  }

  Recycler(const Recycler&) = delete;
  Recycler& operator=(const Recycler&) = delete;

 private:
  // Enough for the objects one thread releases before it makes new ones in
  // a step (a pair releases last step's prediction before making the next);
  // beyond it, released objects are simply deleted.
  static constexpr std::size_t kCapacity = 256;

  Recycler() {
    objects_.reserve(kCapacity);
    blocks_.reserve(kCapacity);
  }
  ~Recycler() {
    // Objects destroyed below may release others: those are deleted at once.
    gone_ = true;
    for (D* object : objects_) delete object;
    for (void* block : blocks_) ::operator delete(block);
  }

  static thread_local bool gone_;
  std::vector<D*> objects_;
  std::vector<void*> blocks_;
  std::size_t blockSize_ = 0;
};

template <class D>
thread_local bool Recycler<D>::gone_ = false;

/** Allocates the control blocks of recycled objects from the recycler of their type. */
template <class T, class D>
struct RecyclingAllocator {
  typedef T value_type;  // rebound by std::allocator_traits' default (the first template argument)

  RecyclingAllocator() = default;
  template <class U>
  RecyclingAllocator(const RecyclingAllocator<U, D>&) {}

  T* allocate(std::size_t n) {
    if (n == 1)
      if (Recycler<D>* recycler = Recycler<D>::local())
        if (void* block = recycler->takeBlock(sizeof(T))) return static_cast<T*>(block);
    return static_cast<T*>(::operator new(n * sizeof(T)));
  }
  void deallocate(T* block, std::size_t n) {
    if (n == 1)
      if (Recycler<D>* recycler = Recycler<D>::local())
        if (recycler->giveBlock(block, sizeof(T))) return;
    ::operator delete(block);
  }

  template <class U>
  bool operator==(const RecyclingAllocator<U, D>&) const {
    return true;
  }
  template <class U>
  bool operator!=(const RecyclingAllocator<U, D>&) const {
    return false;
  }
};

/** The deleter of a made State or Signals: empty it and keep it for the next make(). */
struct DictionaryRecycling {
  template <class D>
  static boost::shared_ptr<D> make() {
    Recycler<D>* recycler = Recycler<D>::local();
    D* object = recycler != nullptr ? recycler->take() : nullptr;
    if (object == nullptr) object = new D();
    // If the control block cannot be allocated, shared_ptr deletes object.
    return boost::shared_ptr<D>(object, Release<D>(), RecyclingAllocator<D, D>());
  }

  template <class D>
  struct Release {
    void operator()(D* object) const noexcept {
      object->recycle();
      Recycler<D>* recycler = Recycler<D>::local();
      if (recycler == nullptr || !recycler->give(object)) delete object;
    }
  };
};

}  // namespace detail

State::Ptr State::make() { return detail::DictionaryRecycling::make<State>(); }

Signals::Ptr Signals::make() { return detail::DictionaryRecycling::make<Signals>(); }

}  // namespace HAMMER
