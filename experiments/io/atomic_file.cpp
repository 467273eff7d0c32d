#include "experiments/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace lwr {

void syncPath(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot open '" + path + "' to sync");
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw std::system_error(err, std::generic_category(), "cannot sync '" + path + "'");
}

void replaceDurably(const std::string& tmp, const std::string& path) {
  // The rename must not become visible before the data are on disk, or a
  // crash could leave a complete-looking name over an empty file.
  syncPath(tmp);
  std::filesystem::rename(tmp, path);
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  syncPath(dir.string(), true);
}

void writeTextDurably(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + tmp + "'");
  }
  replaceDurably(tmp, path);
}

}  // namespace lwr
