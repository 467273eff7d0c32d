#pragma once
// RAII handles and error capture for the HDF5 C API, shared by the writer
// (experiments/hdf5_writer) and the reader (analysis/hdf5_reader).
#include <hdf5.h>

#include <cstdlib>
#include <cstring>
#include <functional>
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

// Closers for the objects that hold unwritten data (docs/design.md sec. 8).
// HDF5 1.10 frees a dataset or file whose close failed to write, yet keeps its
// id registered, and the library's shutdown at exit then closes it again: a
// crash (SIGSEGV in H5F__close_cb) after a full disk. An explicit flush first
// fails with the object intact; ErrorCapture's I/O hook then gets a chance to
// make writing possible again (experiments/io/atomic_file.h), so the close
// itself succeeds. The first failure is returned.
inline herr_t flushAndCloseDataset(hid_t id) {
  const herr_t flushed = H5Dflush(id);
  const herr_t closed = H5Dclose(id);
  return flushed < 0 ? flushed : closed;
}
inline herr_t flushAndCloseFile(hid_t id) {
  const herr_t flushed = H5Fflush(id, H5F_SCOPE_LOCAL);
  const herr_t closed = H5Fclose(id);
  return flushed < 0 ? flushed : closed;
}

template <class T>
T check(T status, const std::string& what) {
  if (status < 0) throw std::runtime_error(what);
  return status;
}

// While alive, HDF5 errors on this thread are recorded instead of printed to
// stderr, so the exception can carry HDF5's own reason (e.g. "errno = 2, No
// such file or directory") and a failed write prints nothing twice.
// `on_io_error` runs once, at the first low-level I/O failure (a full disk),
// inside HDF5's error report: it must not call HDF5.
class ErrorCapture {
 public:
  explicit ErrorCapture(std::function<void()> on_io_error = {}) : on_io_error_(std::move(on_io_error)) {
    H5Eget_auto2(H5E_DEFAULT, &old_func_, &old_data_);
    H5Eset_auto2(H5E_DEFAULT, &ErrorCapture::record, this);
  }
  ~ErrorCapture() { H5Eset_auto2(H5E_DEFAULT, old_func_, old_data_); }
  ErrorCapture(const ErrorCapture&) = delete;
  ErrorCapture& operator=(const ErrorCapture&) = delete;

  // The most specific message of the first failure; later ones are usually
  // consequences of it (closing after an error). One line.
  const std::string& firstError() const { return first_; }
  // The system's reason for the first low-level I/O failure ("No space left
  // on device"); empty when there was none.
  std::string ioReason() const { return io_errno_ > 0 ? std::strerror(io_errno_) : std::string(); }

 private:
  static herr_t record(hid_t stack, void* self) noexcept {
    auto* capture = static_cast<ErrorCapture*>(self);
    H5Ewalk2(stack, H5E_WALK_UPWARD, &ErrorCapture::innermost, capture);
    return 0;
  }
  static herr_t innermost(unsigned n, const H5E_error2_t* err, void* self) noexcept {
    if (n != 0 || err == nullptr) return 0;
    auto* capture = static_cast<ErrorCapture*>(self);
    try {
      const std::string desc = err->desc ? err->desc : "unknown error";
      const bool io = err->maj_num == H5E_IO_g;
      if (capture->first_.empty()) {
        // The I/O messages carry a time stamp, buffer address etc. after the
        // first ':'; the errno is kept as ioReason().
        std::string text = std::string(err->func_name ? err->func_name : "?") + "(): " +
                           (io ? desc.substr(0, desc.find(':')) : desc);
        for (char& c : text)
          if (c == '\n' || c == '\r') c = ' ';
        capture->first_ = text;
      }
      if (io && !capture->io_seen_) {
        capture->io_seen_ = true;
        const std::size_t at = desc.find("errno = ");
        if (at != std::string::npos) capture->io_errno_ = std::atoi(desc.c_str() + at + 8);
        if (capture->on_io_error_) capture->on_io_error_();
      }
    } catch (...) {  // no exception may cross the C library
    }
    return 0;
  }

  std::function<void()> on_io_error_;
  H5E_auto2_t old_func_ = nullptr;
  void* old_data_ = nullptr;
  std::string first_;
  bool io_seen_ = false;
  int io_errno_ = 0;
};

}  // namespace lwr::h5
