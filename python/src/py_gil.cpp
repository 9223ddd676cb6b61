#include "bindings.hpp"

namespace HAMMER {
namespace python {

namespace {

// The thread state a thread unknown to Python (a Core worker) keeps for its
// whole life. PyGILState_Ensure alone would create and destroy one per call,
// which costs more than the call itself; holding one count of it here keeps
// it, and later Ensure/Release pairs only take and give back the GIL.
class ThreadStateKeeper {
 public:
  ThreadStateKeeper() {
    if (PyGILState_GetThisThreadState() != nullptr) return;  // a Python thread
    PyGILState_Ensure();
    state_ = PyEval_SaveThread();
  }
  ~ThreadStateKeeper() {
    // At interpreter shutdown the thread state is freed with the interpreter;
    // taking the GIL then would end this thread.
    if (state_ == nullptr || !Py_IsInitialized() || _Py_IsFinalizing()) return;
    PyEval_RestoreThread(state_);
    PyGILState_Release(PyGILState_UNLOCKED);
  }
  ThreadStateKeeper(const ThreadStateKeeper&) = delete;
  ThreadStateKeeper& operator=(const ThreadStateKeeper&) = delete;

 private:
  PyThreadState* state_ = nullptr;
};

}  // namespace

GilAcquire::GilAcquire() {
  static thread_local ThreadStateKeeper keeper;
  state_ = PyGILState_Ensure();
}

GilAcquire::~GilAcquire() { PyGILState_Release(state_); }

PyRef::PyRef(py::handle object)
    : object_(new py::object(py::reinterpret_borrow<py::object>(object)), [](py::object* held) {
        if (!Py_IsInitialized()) {
          // The interpreter is gone, and with it every object: only forget it.
          held->release();
          delete held;
          return;
        }
        GilAcquire gil;
        delete held;
      }) {}

}  // namespace python
}  // namespace HAMMER
