// The extension module hammer._hammer; the package hammer (python/hammer)
// re-exports it.

#include "bindings.hpp"

PYBIND11_MODULE(_hammer, m) { HAMMER::python::defineModule(m); }
