#pragma once
// The one error model of the project. Bad input (an option value, a model
// file, a grid file, a stored run that cannot be re-run) throws InputError
// or a type derived from it: the programs exit with code 2 and print its
// message, which names the option, file or line and the allowed range.
// Anything else is a failure of the program or of the machine: exit 1.
// Invariants that only a programming error can break are checked with
// require(), which throws std::logic_error (exit 1), never InputError.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace lwr {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws std::logic_error(message) when `condition` is false.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw std::logic_error(message);
}

// Why `path` cannot be read as an input file ("'x' does not exist", "'x' is a
// directory", "'x' is not a regular file"), or "" when it is a regular file.
// std::ifstream opens a directory and reads /dev/zero without end, so the
// readers ask first.
inline std::string regularFileProblem(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) return "the file name is empty";
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) return "'" + path + "' does not exist";
  if (fs::is_directory(st)) return "'" + path + "' is a directory";
  if (!fs::is_regular_file(st)) return "'" + path + "' is not a regular file (a device, FIFO or socket)";
  return "";
}

// True when `path` exists but is not a regular file (a missing file is
// left to the reader's own "cannot open" message).
inline bool existsNotRegular(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec);
}

// Throws InputError("OPTION: <problem>; allowed: a regular file") unless
// `path` is a regular file.
inline void requireRegularFile(const std::string& option, const std::string& path) {
  const std::string problem = regularFileProblem(path);
  if (!problem.empty()) throw InputError(option + ": " + problem + "; allowed: a regular file");
}

}  // namespace lwr
