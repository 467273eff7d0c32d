#pragma once
// HDF5 objects as the writer stores them (private to experiments/io/): types,
// attributes, groups, chunked datasets and compound tables, on the C API with
// the RAII handle of analysis/hdf5_handle.h. The C API gives return codes
// instead of the C++ API's non-std exceptions, and creation-order properties
// that the 1.10 C++ API cannot pass to createGroup. Every function throws
// std::runtime_error naming the object when HDF5 fails.
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "analysis/hdf5_handle.h"
#include "analysis/run_result.h"

namespace lwr::h5 {

// Fixed-length string fields are at least this wide (bytes, NUL included) so
// that files of similar runs share one table layout; longer values widen the
// field instead of being truncated.
constexpr std::size_t kMinNameWidth = 64;
constexpr std::size_t kMinKindWidth = 32;

Handle copyType(hid_t predefined);
// UTF-8 strings: the command line and failure reasons may hold any text.
// H5T_VARIABLE or a fixed width (NUL-terminated).
Handle stringType(std::size_t width_or_variable);

// Tracks the creation order of links and attributes, so that readers (h5py,
// listRuns) list runs, datasets and parameters in the order written.
Handle createGroup(hid_t parent, const std::string& name);

// Closing the file fails (instead of silently staying open) if an object leaked;
// files and datasets are flushed before they are closed (analysis/hdf5_handle.h).
Handle createFile(const std::string& file_path);

// Reserves disk space for what will be written to `file` (experiments/io/atomic_file.h,
// reserveSpace), named `path` in the message.
void reserveFileSpace(hid_t file, const std::string& path, std::uint64_t bytes);

// A scalar variable-length UTF-8 string.
void writeStringAttribute(hid_t loc, const std::string& name, const std::string& value);
// A 1-D array of variable-length UTF-8 strings, shape (0,) when empty.
void writeStringListAttribute(hid_t loc, const std::string& name, const std::vector<std::string>& values);
// shape {} is a scalar attribute, {n} a 1-D one (n = 0 allowed).
void writeDoubleAttribute(hid_t loc, const std::string& name, const std::vector<hsize_t>& shape,
                          const double* values);
// double -> float64 scalar, string -> string, vector<double> -> 1-D float64.
void writeAttribute(hid_t loc, const std::string& name, const AttributeValue& value);

// Chunked (up to kChunkRows rows) with shuffle + deflate when shape[0] >= 1;
// contiguous when empty (HDF5 needs chunk dimensions >= 1).
Handle createDataset(hid_t loc, const std::string& name, hid_t file_type, const std::vector<hsize_t>& shape);

// A table built column by column (float64, int32, fixed-length string),
// packed in the order the columns are added, written as a 1-D compound
// dataset with a `description` attribute.
class Table {
 public:
  explicit Table(std::size_t rows) : rows_(rows) {}

  void addDouble(const std::string& name, std::vector<double> values);
  void addInt(const std::string& name, std::vector<int> values);
  // A float64 array of `length` >= 1 values in each row (HDF5 array type of
  // shape (length,)); `values` holds the rows back to back.
  void addDoubleArray(const std::string& name, std::size_t length, std::vector<double> values);
  // Width: the longest value plus its NUL, and at least min_width. Never truncates.
  void addString(const std::string& name, std::vector<std::string> values, std::size_t min_width);

  void write(hid_t loc, const std::string& name, const std::string& description) const;

 private:
  enum class Kind { kDouble, kInt, kString, kDoubleArray };
  struct Column {
    std::string name;
    Kind kind;
    std::size_t width;  // bytes in a row
    std::vector<double> doubles;
    std::vector<int> ints;
    std::vector<std::string> strings;
  };

  static Handle memberType(const Column& c, bool in_file);
  void pack(std::size_t first, std::size_t count, std::size_t row_size, std::vector<unsigned char>& buffer) const;

  std::size_t rows_;
  std::vector<Column> columns_;
};

}  // namespace lwr::h5
