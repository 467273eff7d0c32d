#pragma once
// Durable replacement of a file (docs/design.md sec. 8: no output is ever left
// half-written, and a crash loses nothing that was reported written): the
// data are written to `tmp`, fsync'ed, renamed over `path`, and the directory
// is fsync'ed so that the rename itself survives a power loss.
#include <string>

namespace lwr {

// fsync of a file, or of a directory (its entries).
void syncPath(const std::string& path, bool directory = false);

// fsync(tmp), rename(tmp, path), fsync(directory of path). Throws
// std::system_error / std::filesystem::filesystem_error.
void replaceDurably(const std::string& tmp, const std::string& path);

// `text` into `path` through path + ".tmp" and replaceDurably.
void writeTextDurably(const std::string& path, const std::string& text);

}  // namespace lwr
