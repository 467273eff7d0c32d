#include "experiments/io/run_journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "experiments/io/atomic_file.h"
#include "experiments/io/journal_codec.h"

namespace lwr {
namespace fs = std::filesystem;
using journal::Decoder;
using journal::Encoder;
namespace {

constexpr char kMagic[8] = {'L', 'W', 'R', 'J', 'R', 'N', 'L', '1'};
constexpr char kModelRecord = 'M', kCaseRecord = 'C', kEndRecord = 'E';

std::string sequenceName(std::size_t n, const char* extension) {
  char name[64];
  std::snprintf(name, sizeof name, "journal-%06zu%s", n, extension);
  return name;
}

// A record: kind, case index, ok flag, payload size, payload, FNV-1a of the payload.
std::string frame(char kind, std::uint64_t case_index, bool ok, const std::string& payload) {
  Encoder e;
  e.u8(static_cast<unsigned char>(kind));
  e.u64(case_index);
  e.u8(ok ? 1 : 0);
  e.u64(payload.size());
  std::string bytes = e.take();
  bytes += payload;
  Encoder tail;
  tail.u64(journal::fnv1a(payload));
  bytes += tail.take();
  return bytes;
}

struct FrameHeader {
  char kind = 0;
  std::uint64_t case_index = 0;
  bool ok = false;
  std::uint64_t size = 0;
};
constexpr std::size_t kHeaderBytes = 1 + 8 + 1 + 8;

bool readHeader(std::istream& in, FrameHeader& h) {
  char bytes[kHeaderBytes];
  if (!in.read(bytes, kHeaderBytes)) return false;
  Decoder d(std::string(bytes, kHeaderBytes), "");
  h.kind = static_cast<char>(d.u8());
  h.case_index = d.u64();
  h.ok = d.u8() != 0;
  h.size = d.u64();
  return true;
}

// The payload after a header, checked against its checksum; false when cut short or damaged.
bool readPayload(std::istream& in, std::uint64_t size, std::string& payload) {
  if (size > (std::uint64_t{1} << 40)) return false;
  payload.resize(size);
  char sum[8];
  if (!in.read(payload.data(), static_cast<std::streamsize>(size)) || !in.read(sum, 8)) return false;
  return Decoder(std::string(sum, 8), "").u64() == journal::fnv1a(payload);
}

// One committed file into the index; false when a record is unreadable (the
// records before it are kept).
bool scanFile(const std::string& path, std::size_t file_index, JournalIndex& index) {
  std::ifstream in(path, std::ios::binary);
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, kMagic, 8) != 0) return false;
  std::string payload;
  while (true) {
    FrameHeader h;
    const std::uint64_t offset = static_cast<std::uint64_t>(in.tellg());
    if (!readHeader(in, h) || !readPayload(in, h.size, payload)) return false;
    if (h.kind == kEndRecord) return true;
    if (h.kind == kModelRecord) {
      Decoder d(payload, path);
      std::string sha = d.str();
      index.model_files[file_index][sha] = d.str();
    } else if (h.kind == kCaseRecord) {
      index.records[static_cast<std::size_t>(h.case_index)] = JournalRecord{file_index, offset, h.size, h.ok};
    } else {
      return false;
    }
  }
}

}  // namespace

JournalIndex scanJournal(const std::string& dir) {
  JournalIndex index;
  std::map<std::size_t, std::string> committed;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    unsigned long n = 0;
    char extension[8] = {};
    if (std::sscanf(name.c_str(), "journal-%6lu.%3s", &n, extension) != 2) continue;
    if (std::string(extension) == "tmp") fs::remove(entry.path(), ec);  // a commit cut short
    else if (name == sequenceName(n, ".jrn")) committed.emplace(n, entry.path().string());
    index.next_sequence = std::max<std::size_t>(index.next_sequence, n + 1);
  }
  for (const auto& [n, path] : committed) {
    index.files.push_back(path);
    index.model_files.emplace_back();
    if (!scanFile(path, index.files.size() - 1, index)) index.damaged.push_back(path);
  }
  return index;
}

JournalEntry readJournalEntry(const JournalIndex& index, std::size_t case_index) {
  const JournalRecord& r = index.records.at(case_index);
  const std::string& path = index.files[r.file];
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(r.offset));
  FrameHeader h;
  std::string payload;
  if (!in || !readHeader(in, h) || h.kind != kCaseRecord || h.case_index != case_index || !readPayload(in, h.size, payload))
    throw std::runtime_error("cannot read case " + std::to_string(case_index) + " back from the journal '" + path +
                             "' (changed since it was scanned)");
  JournalEntry e;
  e.case_index = case_index;
  Decoder d(payload, path);
  journal::decodeRun(d, index.model_files[r.file], e.run);
  e.timing = journal::decodeAttributes(d);
  return e;
}

JournalWriter::JournalWriter(std::string dir, std::size_t first_sequence, Hook before_rename)
    : dir_(std::move(dir)), sequence_(first_sequence), before_rename_(std::move(before_rename)),
      syncer_([this] { syncLoop(); }) {}

JournalWriter::~JournalWriter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  syncer_.join();
  if (fd_ < 0) return;
  ::close(fd_);
  std::error_code ec;
  fs::remove(tmpPath(), ec);
}

// fsync, close and rename of every closed group waiting, in order, then one
// fsync of the folder for all of them: when the disk is slow (another
// process writing) the groups queue up, and one folder sync instead of one
// per group keeps the queue short. After a failure the later groups are
// dropped (their .tmp stays for resume to remove).
void JournalWriter::syncLoop() {
  while (true) {
    std::deque<Closed> batch;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return stop_ || !closed_.empty(); });
      if (closed_.empty()) return;
      batch.swap(closed_);
      busy_ = true;
    }
    std::exception_ptr error;
    try {
      for (std::size_t k = 0; k < batch.size(); ++k) syncGroup(batch[k], batch, k);
      syncPath(dir_, true);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    busy_ = false;
    if (error && !error_) error_ = error;
    if (error_)
      for (const Closed& rest : closed_) ::close(rest.fd);
    if (error_) closed_.clear();
    changed_.notify_all();
  }
}

// Group k of `batch`: on a failure the groups after it are closed unsynced.
void JournalWriter::syncGroup(const Closed& c, const std::deque<Closed>& batch, std::size_t k) {
  const int rc = ::fsync(c.fd);
  const int err = errno;
  ::close(c.fd);
  try {
    if (rc != 0) throw std::system_error(err, std::generic_category(), "cannot sync the journal '" + c.tmp + "'");
    if (before_rename_) before_rename_(c.number);
    fs::rename(c.tmp, c.final);
  } catch (...) {
    for (std::size_t j = k + 1; j < batch.size(); ++j) ::close(batch[j].fd);
    throw;
  }
}

void JournalWriter::rethrow() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
}

void JournalWriter::sync() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return (closed_.empty() && !busy_) || error_; });
  if (error_) std::rethrow_exception(error_);
}

std::string JournalWriter::tmpPath() const { return (fs::path(dir_) / sequenceName(sequence_, ".tmp")).string(); }
std::string JournalWriter::finalPath() const { return (fs::path(dir_) / sequenceName(sequence_, ".jrn")).string(); }

void JournalWriter::writeAll(const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::system_error(errno, std::generic_category(), "cannot write the journal '" + tmpPath() + "'");
    done += static_cast<std::size_t>(n);
  }
}

void JournalWriter::open() {
  fd_ = ::open(tmpPath().c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "cannot create the journal '" + tmpPath() + "'");
  model_files_.clear();
  writeAll(std::string(kMagic, 8));
}

void JournalWriter::add(std::size_t case_index, const RunResult& run, const AttributeList& timing) {
  rethrow();
  if (fd_ < 0) open();
  std::string bytes;
  for (const ModelFileUse& m : run.model_files) {
    if (!model_files_.insert(m.sha256).second) continue;
    Encoder e;
    e.str(m.sha256);
    e.str(m.content);
    bytes += frame(kModelRecord, 0, true, e.take());
  }
  Encoder e;
  journal::encodeRun(e, run);
  journal::encodeAttributes(e, timing);
  bytes += frame(kCaseRecord, case_index, run.status.ok(), e.take());
  writeAll(bytes);
  ++pending_;
}

void JournalWriter::commit() {
  rethrow();
  if (pending_ == 0) return;
  writeAll(frame(kEndRecord, pending_, true, std::string()));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_.push_back(Closed{fd_, tmpPath(), finalPath(), ++commits_});
  }
  changed_.notify_all();
  fd_ = -1;
  ++sequence_;
  pending_ = 0;
}

}  // namespace lwr
