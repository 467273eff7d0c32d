#include "experiments/io/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/sendfile.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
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

namespace {

thread_local bool file_size_limit_raised = false;
thread_local rlimit saved_file_size_limit{};

void raiseFileSizeLimit() noexcept {
  rlimit limit{};
  if (file_size_limit_raised || ::getrlimit(RLIMIT_FSIZE, &limit) != 0 || limit.rlim_cur == limit.rlim_max) return;
  saved_file_size_limit = limit;
  limit.rlim_cur = limit.rlim_max;
  file_size_limit_raised = ::setrlimit(RLIMIT_FSIZE, &limit) == 0;
}

// The copy keeps what was written so far, because the library may read its
// metadata back while closing. The file offset is carried over for writers
// that do not use pwrite.
bool moveToMemory(int fd) noexcept {
  struct stat st {};
  if (::fstat(fd, &st) != 0) return false;
  const int mem = ::memfd_create("lwr-discarded-output", MFD_CLOEXEC);
  if (mem < 0) return false;
  off_t offset = 0;
  while (offset < st.st_size) {
    if (::sendfile(mem, fd, &offset, static_cast<std::size_t>(st.st_size - offset)) <= 0) {
      ::close(mem);
      return false;
    }
  }
  const off_t position = ::lseek(fd, 0, SEEK_CUR);
  const bool moved = position >= 0 && ::lseek(mem, position, SEEK_SET) == position && ::dup2(mem, fd) == fd;
  ::close(mem);
  return moved;
}

}  // namespace

void restoreFileSizeLimit() noexcept {
  if (!file_size_limit_raised) return;
  ::setrlimit(RLIMIT_FSIZE, &saved_file_size_limit);
  file_size_limit_raised = false;
}

bool moveOpenFileToMemory(const std::string& path) noexcept {
  char target[PATH_MAX];
  if (::realpath(path.c_str(), target) == nullptr) return false;
  raiseFileSizeLimit();
  DIR* fds = ::opendir("/proc/self/fd");
  if (fds == nullptr) return false;
  bool moved = false;
  const int own = ::dirfd(fds);
  while (const dirent* entry = ::readdir(fds)) {
    char* end = nullptr;
    const long fd = std::strtol(entry->d_name, &end, 10);
    if (end == entry->d_name || *end != '\0' || fd == own) continue;
    char link[PATH_MAX];
    const std::string proc = std::string("/proc/self/fd/") + entry->d_name;
    const ssize_t n = ::readlink(proc.c_str(), link, sizeof link - 1);
    if (n <= 0) continue;
    link[n] = '\0';
    if (std::strcmp(link, target) == 0) moved = moveToMemory(static_cast<int>(fd)) || moved;
  }
  ::closedir(fds);
  return moved;
}

void claimNewFile(const std::string& path, std::size_t bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot create '" + path + "'");
  const std::string zeros(bytes, '\0');
  std::size_t done = 0;
  int err = 0;
  while (done < bytes && err == 0) {  // a short write is retried for its reason
    const ssize_t n = ::write(fd, zeros.data() + done, bytes - done);
    if (n > 0) done += static_cast<std::size_t>(n);
    else err = n < 0 ? errno : ENOSPC;
  }
  ::close(fd);
  if (err != 0) throw std::system_error(err, std::generic_category(), "cannot write '" + path + "'");
}

void reserveSpace(int fd, const std::string& path, std::uint64_t bytes) {
  const std::string what = "cannot reserve " + std::to_string(bytes) + " bytes for '" + path + "'";
  // FALLOC_FL_KEEP_SIZE is not held to the file size limit; the writes are.
  rlimit limit{};
  if (::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY && bytes > limit.rlim_cur)
    throw std::system_error(EFBIG, std::generic_category(), what);
  if (bytes == 0 || ::fallocate(fd, FALLOC_FL_KEEP_SIZE, 0, static_cast<off_t>(bytes)) == 0) return;
  if (errno == EOPNOTSUPP || errno == ENOSYS) return;
  throw std::system_error(errno, std::generic_category(), what);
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
