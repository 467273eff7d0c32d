#pragma once
// Durable replacement of a file (docs/design.md sec. 8: no output is ever left
// half-written, and a crash loses nothing that was reported written): the
// data are written to `tmp`, fsync'ed, renamed over `path`, and the directory
// is fsync'ed so that the rename itself survives a power loss.
#include <cstddef>
#include <cstdint>
#include <string>

namespace lwr {

// fsync of a file, or of a directory (its entries).
void syncPath(const std::string& path, bool directory = false);

// fsync(tmp), rename(tmp, path), fsync(directory of path). Throws
// std::system_error / std::filesystem::filesystem_error.
void replaceDurably(const std::string& tmp, const std::string& path);

// After a failed write to `path` (a temporary being discarded, e.g. on a full
// disk): every descriptor of this process open on it is moved onto an
// in-memory copy of its contents (memfd), so that the writes still pending in
// a library's caches succeed and its handles close cleanly (see
// analysis/hdf5_handle.h: HDF5 1.10 cannot close a file whose final write
// fails). Only system calls: safe inside HDF5's error report. Returns
// whether a descriptor was moved.
// A file size limit (RLIMIT_FSIZE, `ulimit -f`) would stop the copy too: its
// soft limit is raised to the hard one until `restoreFileSizeLimit()`.
bool moveOpenFileToMemory(const std::string& path) noexcept;
void restoreFileSizeLimit() noexcept;

// Creates (truncating) `path` with `bytes` zero bytes, or throws
// std::system_error naming it with the system's reason. Called before HDF5
// creates a file there: HDF5 1.10 writes its superblock inside H5Fcreate and,
// when that first write fails, cannot release the half-made file (its
// shutdown at exit then loops, "infinite loop closing library"). The space
// released by H5Fcreate's truncation is what its first write reuses.
void claimNewFile(const std::string& path, std::size_t bytes);

// Reserves `bytes` of disk space for the open file `fd` (named `path` in the
// message) without changing its size (fallocate, FALLOC_FL_KEEP_SIZE), so
// that writes within them cannot fail for want of space; closing the file
// (truncation to its size) returns what was not used. Throws
// std::system_error when the space is not there; a file system without
// fallocate reserves nothing and is not an error.
void reserveSpace(int fd, const std::string& path, std::uint64_t bytes);

// `text` into `path` through path + ".tmp" and replaceDurably.
void writeTextDurably(const std::string& path, const std::string& text);

}  // namespace lwr
