/// Ctrl-C in a job that runs without the GIL (runs_py.cpp, sweep_py.cpp).
#pragma once
#include <pybind11/pybind11.h>

#include <csignal>
#include <memory>

namespace vibrocoat::python {

namespace py = pybind11;

/// Ctrl-C while a job runs without the GIL: the job's stop check takes the GIL, runs Python's
/// signal handlers and, on KeyboardInterrupt (or any error they raise), keeps it to re-raise
/// once the job has stopped.
class PythonStop {
 public:
  int operator()() {
    py::gil_scoped_acquire gil;
    if (error_) return SIGINT;
    if (PyErr_CheckSignals() != 0) {
      error_ = std::make_unique<py::error_already_set>();
      return SIGINT;
    }
    return 0;
  }
  void keep(py::error_already_set&& e) {
    if (!error_) error_ = std::make_unique<py::error_already_set>(std::move(e));
  }
  [[noreturn]] void rethrow() {
    py::error_already_set e = std::move(*error_);
    error_.reset();
    throw e;
  }
  bool raised() const { return error_ != nullptr; }

 private:
  std::unique_ptr<py::error_already_set> error_;
};

}  // namespace vibrocoat::python
