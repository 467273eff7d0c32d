#include "experiments/io/hdf5_objects.h"

#include <algorithm>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "experiments/io/atomic_file.h"

namespace lwr::h5 {
namespace {

// Chosen by measurement (docs/performance.md, "Batches"): the rotor study's
// 12 runs of 1101 ticks cost the writer 0.41 s of CPU at deflate 4, 0.36 s at
// 1 and 0.33 s at 1 with 4096-row chunks (one chunk per dataset of such a
// run), for 5.47, 5.59 and 5.50 MB (without shuffle 6.10 MB, without deflate
// 29.5 MB). 4096 × 7 × 3 float64 = 672 KiB, under the 1 MiB chunk cache.
constexpr hsize_t kChunkRows = 4096;
constexpr unsigned kDeflateLevel = 1;
constexpr std::size_t kClaimedBytes = 4096;  // a block: more than H5Fcreate's superblock (96 bytes)

Handle simpleSpace(const std::vector<hsize_t>& shape) {
  return Handle(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr), H5Sclose,
                "H5Screate_simple failed");
}

Handle scalarSpace() { return Handle(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate failed"); }

// A table's rows are kilobytes wide (/parameters: about 6.5 kB), so its
// chunks hold at most kTableChunkBytes: 4096 such rows would be a 27 MB chunk,
// far over the 1 MiB chunk cache, filtered in one piece at the end of a batch.
constexpr std::size_t kTableChunkBytes = std::size_t{1} << 20;

Handle datasetCreation(const std::vector<hsize_t>& shape, hsize_t chunk_rows = kChunkRows) {
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate failed");
  if (shape[0] == 0) return dcpl;
  std::vector<hsize_t> chunk = shape;
  chunk[0] = std::min(shape[0], chunk_rows);
  check(H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk failed");
  check(H5Pset_shuffle(dcpl.id()), "H5Pset_shuffle failed");  // before deflate: byte planes compress better
  check(H5Pset_deflate(dcpl.id(), kDeflateLevel), "H5Pset_deflate failed");
  return dcpl;
}

}  // namespace

Handle copyType(hid_t predefined) { return Handle(H5Tcopy(predefined), H5Tclose, "H5Tcopy failed"); }

Handle stringType(std::size_t width_or_variable) {
  Handle type = copyType(H5T_C_S1);
  check(H5Tset_size(type.id(), width_or_variable), "H5Tset_size failed");
  check(H5Tset_cset(type.id(), H5T_CSET_UTF8), "H5Tset_cset failed");
  if (width_or_variable != H5T_VARIABLE) check(H5Tset_strpad(type.id(), H5T_STR_NULLTERM), "H5Tset_strpad failed");
  return type;
}

Handle createGroup(hid_t parent, const std::string& name) {
  const Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "H5Pcreate failed");
  const unsigned order = H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED;
  check(H5Pset_link_creation_order(gcpl.id(), order), "H5Pset_link_creation_order failed");
  check(H5Pset_attr_creation_order(gcpl.id(), order), "H5Pset_attr_creation_order failed");
  return Handle(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT), H5Gclose,
                "cannot create group '" + name + "'");
}

Handle createFile(const std::string& file_path) {
  claimNewFile(file_path, kClaimedBytes);
  const Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "H5Pcreate failed");
  check(H5Pset_fclose_degree(fapl.id(), H5F_CLOSE_SEMI), "H5Pset_fclose_degree failed");
  return Handle(H5Fcreate(file_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()), flushAndCloseFile,
                "cannot create '" + file_path + "'");
}

// The variable-length string type and the scalar space of every attribute,
// made once: a run group has ~200 attributes, and each H5Tcopy/H5Screate
// costs about as much as writing one.
hid_t variableStringType() {
  static const Handle type = stringType(H5T_VARIABLE);
  return type.id();
}
hid_t scalarSpaceId() {
  static const Handle space = scalarSpace();
  return space.id();
}

void reserveFileSpace(hid_t file, const std::string& path, std::uint64_t bytes) {
  void* handle = nullptr;
  check(H5Fget_vfd_handle(file, H5P_DEFAULT, &handle), "H5Fget_vfd_handle failed");
  reserveSpace(*static_cast<int*>(handle), path, bytes);  // the default (sec2) driver's handle is the fd
}

void writeStringAttribute(hid_t loc, const std::string& name, const std::string& value) {
  const Handle attr(H5Acreate2(loc, name.c_str(), variableStringType(), scalarSpaceId(), H5P_DEFAULT, H5P_DEFAULT),
                    H5Aclose, "cannot create attribute '" + name + "'");
  const char* data = value.c_str();
  check(H5Awrite(attr.id(), variableStringType(), &data), "cannot write attribute '" + name + "'");
}

void writeStringListAttribute(hid_t loc, const std::string& name, const std::vector<std::string>& values) {
  const Handle type = stringType(H5T_VARIABLE);
  const Handle space = simpleSpace({values.size()});
  const Handle attr(H5Acreate2(loc, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                    "cannot create attribute '" + name + "'");
  std::vector<const char*> data;
  for (const std::string& v : values) data.push_back(v.c_str());
  if (!data.empty()) check(H5Awrite(attr.id(), type.id(), data.data()), "cannot write attribute '" + name + "'");
}

void writeDoubleAttribute(hid_t loc, const std::string& name, const std::vector<hsize_t>& shape,
                          const double* values) {
  const std::optional<Handle> space = shape.empty() ? std::nullopt : std::optional<Handle>(simpleSpace(shape));
  const Handle attr(H5Acreate2(loc, name.c_str(), H5T_IEEE_F64LE, space ? space->id() : scalarSpaceId(), H5P_DEFAULT,
                               H5P_DEFAULT),
                    H5Aclose, "cannot create attribute '" + name + "'");
  if (shape.empty() || shape[0] > 0) {
    check(H5Awrite(attr.id(), H5T_NATIVE_DOUBLE, values), "cannot write attribute '" + name + "'");
  }
}

void writeAttribute(hid_t loc, const std::string& name, const AttributeValue& value) {
  if (const auto* d = std::get_if<double>(&value)) {
    writeDoubleAttribute(loc, name, {}, d);
  } else if (const auto* s = std::get_if<std::string>(&value)) {
    writeStringAttribute(loc, name, *s);
  } else {
    const auto& v = std::get<std::vector<double>>(value);
    writeDoubleAttribute(loc, name, {v.size()}, v.data());
  }
}

Handle createDataset(hid_t loc, const std::string& name, hid_t file_type, const std::vector<hsize_t>& shape) {
  const Handle space = simpleSpace(shape);
  const Handle dcpl = datasetCreation(shape);
  return Handle(H5Dcreate2(loc, name.c_str(), file_type, space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                flushAndCloseDataset, "cannot create dataset '" + name + "'");
}

// ---------------------------------------------------------------------------
// Table

void Table::addDouble(const std::string& name, std::vector<double> values) {
  columns_.push_back({name, Kind::kDouble, sizeof(double), std::move(values), {}, {}});
}

void Table::addInt(const std::string& name, std::vector<int> values) {
  columns_.push_back({name, Kind::kInt, sizeof(int), {}, std::move(values), {}});
}

void Table::addDoubleArray(const std::string& name, std::size_t length, std::vector<double> values) {
  if (length == 0 || values.size() != rows_ * length)
    throw std::invalid_argument("table field '" + name + "': an array field needs >= 1 value in each row");
  columns_.push_back({name, Kind::kDoubleArray, length * sizeof(double), std::move(values), {}, {}});
}

void Table::addString(const std::string& name, std::vector<std::string> values, std::size_t min_width) {
  std::size_t width = min_width;
  for (const std::string& v : values) width = std::max(width, v.size() + 1);
  columns_.push_back({name, Kind::kString, width, {}, {}, std::move(values)});
}

void Table::write(hid_t loc, const std::string& name, const std::string& description) const {
  std::size_t row_size = 0;
  for (const Column& c : columns_) row_size += c.width;
  const Handle file_type(H5Tcreate(H5T_COMPOUND, row_size), H5Tclose, "H5Tcreate failed");
  const Handle memory_type(H5Tcreate(H5T_COMPOUND, row_size), H5Tclose, "H5Tcreate failed");
  std::size_t offset = 0;
  for (const Column& c : columns_) {
    check(H5Tinsert(file_type.id(), c.name.c_str(), offset, memberType(c, true).id()),
          "cannot add field '" + c.name + "'");
    check(H5Tinsert(memory_type.id(), c.name.c_str(), offset, memberType(c, false).id()),
          "cannot add field '" + c.name + "'");
    offset += c.width;
  }
  // Packed and written one chunk of rows at a time: the memory of one chunk,
  // not of the whole table, on top of the columns.
  const hsize_t chunk_rows = std::clamp<hsize_t>(kTableChunkBytes / std::max<std::size_t>(row_size, 1), 1, kChunkRows);
  const Handle space = simpleSpace({rows_});
  const Handle dcpl = datasetCreation({rows_}, chunk_rows);
  const Handle ds(H5Dcreate2(loc, name.c_str(), file_type.id(), space.id(), H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                  flushAndCloseDataset, "cannot create dataset '" + name + "'");
  std::vector<unsigned char> buffer;
  for (hsize_t first = 0; first < rows_; first += chunk_rows) {
    const hsize_t count = std::min<hsize_t>(chunk_rows, rows_ - first);
    pack(first, count, row_size, buffer);
    const Handle memory_space = simpleSpace({count});
    check(H5Sselect_hyperslab(space.id(), H5S_SELECT_SET, &first, nullptr, &count, nullptr),
          "H5Sselect_hyperslab failed");
    check(H5Dwrite(ds.id(), memory_type.id(), memory_space.id(), space.id(), H5P_DEFAULT, buffer.data()),
          "cannot write dataset '" + name + "'");
  }
  writeStringAttribute(ds.id(), "description", description);
}

Handle Table::memberType(const Column& c, bool in_file) {
  switch (c.kind) {
    case Kind::kDouble: return copyType(in_file ? H5T_IEEE_F64LE : H5T_NATIVE_DOUBLE);
    case Kind::kInt: return copyType(in_file ? H5T_STD_I32LE : H5T_NATIVE_INT);
    case Kind::kDoubleArray: {
      const hsize_t length = c.width / sizeof(double);
      return Handle(H5Tarray_create2(in_file ? H5T_IEEE_F64LE : H5T_NATIVE_DOUBLE, 1, &length), H5Tclose,
                    "H5Tarray_create2 failed");
    }
    case Kind::kString: break;
  }
  return stringType(c.width);
}

// Rows first .. first + count - 1 back to back into `buffer`; string fields
// NUL-padded to their width.
void Table::pack(std::size_t first, std::size_t count, std::size_t row_size, std::vector<unsigned char>& buffer) const {
  buffer.assign(count * row_size, 0);
  std::size_t offset = 0;
  for (const Column& c : columns_) {
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t r = first + k;
      unsigned char* dst = buffer.data() + k * row_size + offset;
      switch (c.kind) {
        case Kind::kDouble: std::memcpy(dst, &c.doubles[r], sizeof(double)); break;
        case Kind::kInt: std::memcpy(dst, &c.ints[r], sizeof(int)); break;
        case Kind::kString: std::memcpy(dst, c.strings[r].data(), c.strings[r].size()); break;
        case Kind::kDoubleArray: std::memcpy(dst, &c.doubles[r * (c.width / sizeof(double))], c.width); break;
      }
    }
    offset += c.width;
  }
}

}  // namespace lwr::h5
