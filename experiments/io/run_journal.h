#pragma once
// The durable journal of a batch (docs/design.md sec. 4, docs/batch.md
// "Nothing lost"): finished runs are committed in groups to small files from
// which the output file can be rebuilt bit for bit, so that the output
// itself (run_file_writer.h) need never be synced before its end.
//
// A group is written to DIR/journal-NNNNNN.tmp as it fills; its commit
// appends an end record, fsyncs the file, renames it to journal-NNNNNN.jrn
// and fsyncs DIR. A crash therefore loses at most the group being filled (a
// .tmp file, removed on resume) and never damages a committed one. Each record
// carries a 64-bit FNV-1a checksum of its bytes, so that a damaged file
// (disk corruption) is noticed and only its unreadable cases run again.
//
// Records serialise a RunResult exactly (doubles and int32 as their bytes,
// strings with their length), so the file rebuilt from the journal holds the
// same bits as the one written when the cases finished. A model file's text is
// stored once per journal file, its later uses name its SHA-256.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "analysis/run_result.h"
#include "experiments/io/run_file_writer.h"

namespace lwr {

struct JournalEntry {
  std::size_t case_index = 0;
  RunResult run;
  AttributeList timing;  // the case's /timing/cases row
};

// Where the latest record of one case is.
struct JournalRecord {
  std::size_t file = 0;  // index into JournalIndex::files
  std::uint64_t offset = 0;
  std::uint64_t size = 0;
  bool ok = false;  // the run's status is ok
};

struct JournalIndex {
  std::vector<std::string> files;                                  // committed files, in commit order
  std::vector<std::map<std::string, std::string>> model_files;    // per file: sha256 -> content
  std::map<std::size_t, JournalRecord> records;                   // case index -> its latest record
  std::size_t next_sequence = 1;                                   // NNNNNN of the next file
  std::vector<std::string> damaged;                                // files with an unreadable record
};

// The committed files of DIR in commit order, each record checked. Removes
// the .tmp file of a group whose commit was cut short.
JournalIndex scanJournal(const std::string& dir);

// The entry of case `case_index` (which `index` must hold); std::runtime_error
// naming the file when it cannot be read back.
JournalEntry readJournalEntry(const JournalIndex& index, std::size_t case_index);

// Commits are synced on a thread of their own, in order, so that the writer
// (the batch's HDF5 thread) never waits for the disk: commit() returns at
// once, a failed sync is thrown by the next call, and sync() waits for every
// commit handed over.
class JournalWriter {
 public:
  using Hook = std::function<void(std::size_t)>;
  // `before_rename(n)` is called with the commit's number n (1, 2, ... in this
  // process) after the group is synced, before its rename: a test's kill point.
  JournalWriter(std::string dir, std::size_t first_sequence, Hook before_rename = {});
  ~JournalWriter();  // waits for the commits handed over; an uncommitted group's .tmp file is removed
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  // Appends the case to the group being filled (written at once, not synced).
  void add(std::size_t case_index, const RunResult& run, const AttributeList& timing);
  std::size_t pending() const { return pending_; }

  // Closes the group (nothing when it is empty) and hands it to the sync thread.
  void commit();
  // Waits until every commit handed over is durable; throws the first failure.
  void sync();
  std::size_t commits() const { return commits_; }

 private:
  struct Closed {
    int fd;
    std::string tmp, final;
    std::size_t number;
  };
  void open();
  void writeAll(const std::string& bytes);
  void syncLoop();
  void syncGroup(const Closed& c, const std::deque<Closed>& batch, std::size_t k);
  void rethrow();
  std::string tmpPath() const;
  std::string finalPath() const;

  std::string dir_;
  std::size_t sequence_;
  Hook before_rename_;
  int fd_ = -1;
  std::size_t pending_ = 0, commits_ = 0;
  std::set<std::string> model_files_;  // sha256 stored in the open file
  // The sync thread and what it shares with the writer.
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Closed> closed_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread syncer_;
};

}  // namespace lwr
