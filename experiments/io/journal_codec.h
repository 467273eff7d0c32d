#pragma once
// The byte format of the batch journal's records (run_journal.h): integers
// and doubles as their 8 bytes in this machine's order (a journal is read back
// only by the batch that wrote it, on its host), strings and arrays with their
// length first. Private to experiments/io/.
#include <cstdint>
#include <map>
#include <string>

#include "analysis/run_result.h"
#include "experiments/io/run_file_writer.h"

namespace lwr::journal {

std::uint64_t fnv1a(const std::string& bytes);

class Encoder {
 public:
  void u8(unsigned char v) { out_.push_back(static_cast<char>(v)); }
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void str(const std::string& s) {
    u64(s.size());
    out_ += s;
  }
  void raw(const void* data, std::size_t bytes) { out_.append(static_cast<const char*>(data), bytes); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

// Reads what Encoder wrote; std::runtime_error naming `file` when the bytes end early.
class Decoder {
 public:
  Decoder(std::string bytes, std::string file) : in_(std::move(bytes)), file_(std::move(file)) {}
  unsigned char u8() {
    need(1);
    return static_cast<unsigned char>(in_[pos_++]);
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    raw(&v, sizeof v);
    return v;
  }
  double f64() {
    double v = 0;
    raw(&v, sizeof v);
    return v;
  }
  std::string str() {
    const std::uint64_t n = u64();
    need(n);
    std::string s = in_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  void raw(void* data, std::size_t bytes);
  std::size_t count(std::size_t element_bytes);  // a length that must fit in the bytes left

 private:
  void need(std::uint64_t bytes) const;
  std::string in_;
  std::string file_;
  std::size_t pos_ = 0;
};

void encodeAttributes(Encoder& e, const AttributeList& attributes);
AttributeList decodeAttributes(Decoder& d);

// Everything of a RunResult; model files as (path, sha256), their texts from
// `model_files` (sha256 -> content) when decoding.
void encodeRun(Encoder& e, const RunResult& run);
void decodeRun(Decoder& d, const std::map<std::string, std::string>& model_files, RunResult& run);

}  // namespace lwr::journal
