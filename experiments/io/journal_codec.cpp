#include "experiments/io/journal_codec.h"

#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace lwr::journal {
namespace {

enum : unsigned char { kDouble = 0, kString = 1, kVector = 2 };

void encodeValue(Encoder& e, const AttributeValue& value) {
  if (const auto* d = std::get_if<double>(&value)) {
    e.u8(kDouble);
    e.f64(*d);
  } else if (const auto* s = std::get_if<std::string>(&value)) {
    e.u8(kString);
    e.str(*s);
  } else {
    const auto& v = std::get<std::vector<double>>(value);
    e.u8(kVector);
    e.u64(v.size());
    e.raw(v.data(), v.size() * sizeof(double));
  }
}

AttributeValue decodeValue(Decoder& d) {
  switch (d.u8()) {
    case kDouble: return d.f64();
    case kString: return d.str();
    case kVector: {
      std::vector<double> v(d.count(sizeof(double)));
      d.raw(v.data(), v.size() * sizeof(double));
      return v;
    }
    default: throw std::runtime_error("journal: unknown attribute type");
  }
}

// A per-tick field: its rows, then each row's scalars (float64 or int32) as stored in memory.
template <class T>
void encodeSeries(Encoder& e, const RecordField& field, const std::vector<T>& series) {
  using Scalar = typename RecordElement<T>::Scalar;
  e.u64(series.size());
  for (const T& row : series) e.raw(RecordElement<T>::scalars(row), field.rowSize() * sizeof(Scalar));
}

template <class T>
void decodeSeries(Decoder& d, const RecordField& field, std::vector<T>& series) {
  using Scalar = typename RecordElement<T>::Scalar;
  const std::size_t row_bytes = field.rowSize() * sizeof(Scalar);
  series.assign(d.count(row_bytes), RecordElement<T>::zero());
  // The row's own storage: scalars() is const only to serve const rows.
  for (T& row : series) d.raw(const_cast<Scalar*>(RecordElement<T>::scalars(row)), row_bytes);
}

}  // namespace

std::uint64_t fnv1a(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

void Decoder::need(std::uint64_t bytes) const {
  if (bytes > in_.size() - pos_)
    throw std::runtime_error("journal '" + file_ + "': a record ends early (damaged or of another version)");
}

void Decoder::raw(void* data, std::size_t bytes) {
  need(bytes);
  if (bytes) std::memcpy(data, in_.data() + pos_, bytes);
  pos_ += bytes;
}

std::size_t Decoder::count(std::size_t element_bytes) {
  const std::uint64_t n = u64();
  if (element_bytes > 0) need(n * element_bytes);
  return static_cast<std::size_t>(n);
}

void encodeAttributes(Encoder& e, const AttributeList& attributes) {
  e.u64(attributes.size());
  for (const auto& [name, value] : attributes) {
    e.str(name);
    encodeValue(e, value);
  }
}

AttributeList decodeAttributes(Decoder& d) {
  AttributeList list(d.count(2 * sizeof(std::uint64_t)));
  for (auto& [name, value] : list) {
    name = d.str();
    value = decodeValue(d);
  }
  return list;
}

void encodeRun(Encoder& e, const RunResult& run) {
  e.str(run.name);
  e.str(run.status.text());
  encodeAttributes(e, run.parameters);
  e.u64(run.metrics.size());
  for (const auto& [name, value] : run.metrics) {
    e.str(name);
    e.f64(value);
  }
  e.u64(run.text_metrics.size());
  for (const auto& [name, value] : run.text_metrics) {
    e.str(name);
    e.str(value);
  }
  e.u64(run.model_files.size());
  for (const ModelFileUse& m : run.model_files) {
    e.str(m.path);
    e.str(m.sha256);
  }
  e.u64(run.events.size());
  for (const RunEvent& ev : run.events) {
    e.f64(ev.t_s);
    e.str(ev.kind);
    e.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(ev.index)));
    e.f64(ev.value);
  }
  forEachRecordField([&](const RecordField& field, const auto& series) { encodeSeries(e, field, series); }, run);
}

void decodeRun(Decoder& d, const std::map<std::string, std::string>& model_files, RunResult& run) {
  run.name = d.str();
  run.status = RunStatus::parse(d.str());
  run.parameters = decodeAttributes(d);
  run.metrics.resize(d.count(2 * sizeof(std::uint64_t)));
  for (auto& [name, value] : run.metrics) {
    name = d.str();
    value = d.f64();
  }
  run.text_metrics.resize(d.count(2 * sizeof(std::uint64_t)));
  for (auto& [name, value] : run.text_metrics) {
    name = d.str();
    value = d.str();
  }
  run.model_files.resize(d.count(2 * sizeof(std::uint64_t)));
  for (ModelFileUse& m : run.model_files) {
    m.path = d.str();
    m.sha256 = d.str();
    const auto it = model_files.find(m.sha256);
    if (it == model_files.end()) throw std::runtime_error("journal: run '" + run.name + "' names a model file not stored");
    m.content = it->second;
  }
  run.events.resize(d.count(4 * sizeof(std::uint64_t)));
  for (RunEvent& ev : run.events) {
    ev.t_s = d.f64();
    ev.kind = d.str();
    ev.index = static_cast<int>(static_cast<std::int64_t>(d.u64()));
    ev.value = d.f64();
  }
  forEachRecordField([&](const RecordField& field, auto& series) { decodeSeries(d, field, series); }, run);
}

}  // namespace lwr::journal
