#pragma once
// RAII handles and error capture for the HDF5 C API, shared by the writer
// (experiments/hdf5_writer) and the reader (analysis/hdf5_reader).
#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace lwr::h5 {

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer, const std::string& what) : id_(id), closer_(closer) {
    if (id_ < 0) throw std::runtime_error(what);
  }
  ~Handle() { close(); }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, -1)), closer_(other.closer_) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;

  hid_t id() const { return id_; }
  // Closing a file flushes it, so its status matters: returned, not ignored.
  herr_t close() { return id_ < 0 ? 0 : closer_(std::exchange(id_, -1)); }

 private:
  hid_t id_;
  Closer closer_;
};

template <class T>
T check(T status, const std::string& what) {
  if (status < 0) throw std::runtime_error(what);
  return status;
}

// While alive, HDF5 errors on this thread are recorded instead of printed to
// stderr, so the exception can carry HDF5's own reason (e.g. "errno = 2, No
// such file or directory") and a failed write prints nothing twice.
class ErrorCapture {
 public:
  ErrorCapture() {
    H5Eget_auto2(H5E_DEFAULT, &old_func_, &old_data_);
    H5Eset_auto2(H5E_DEFAULT, &ErrorCapture::record, this);
  }
  ~ErrorCapture() { H5Eset_auto2(H5E_DEFAULT, old_func_, old_data_); }
  ErrorCapture(const ErrorCapture&) = delete;
  ErrorCapture& operator=(const ErrorCapture&) = delete;

  // The most specific message of the first failure; later ones are usually
  // consequences of it (closing after an error).
  const std::string& firstError() const { return first_; }

 private:
  static herr_t record(hid_t stack, void* self) noexcept {
    auto* capture = static_cast<ErrorCapture*>(self);
    if (capture->first_.empty()) H5Ewalk2(stack, H5E_WALK_UPWARD, &ErrorCapture::innermost, &capture->first_);
    return 0;
  }
  static herr_t innermost(unsigned n, const H5E_error2_t* err, void* out) noexcept {
    if (n != 0 || err == nullptr) return 0;
    try {
      *static_cast<std::string*>(out) = std::string(err->func_name ? err->func_name : "?") + "(): " +
                                        (err->desc ? err->desc : "unknown error");
    } catch (...) {  // no exception may cross the C library
    }
    return 0;
  }

  H5E_auto2_t old_func_ = nullptr;
  void* old_data_ = nullptr;
  std::string first_;
};

}  // namespace lwr::h5
