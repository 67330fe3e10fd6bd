#include "segue/util/NpzWriter.h"

#include <zip.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <set>

#include "segue/util/AtomicFile.h"
#include "segue/util/NpyWriter.h"

namespace segue {
namespace {

constexpr char kNativeOrder = std::endian::native == std::endian::little ? '<' : '>';

std::string libzipMessage(int code) {
  zip_error_t error;
  zip_error_init_with_code(&error, code);
  std::string message = zip_error_strerror(&error);
  zip_error_fini(&error);
  return message;
}

template <typename T>
std::string_view bytesOf(std::span<const T> values) {
  return {reinterpret_cast<const char*>(values.data()), values.size_bytes()};
}

}  // namespace

void NpzWriter::add(std::string name, std::string_view descriptor, std::string_view data,
                    std::size_t valueCount, std::vector<std::int64_t> shape,
                    std::shared_ptr<const std::string> owned) {
  Array array;
  array.name = std::move(name);
  std::uint64_t expected = 1;
  for (const std::int64_t extent : shape) {
    if (extent < 0) array.problem = "a negative extent in its shape " + npyShapeText(shape);
    expected *= static_cast<std::uint64_t>(std::max<std::int64_t>(extent, 0));
  }
  if (array.problem.empty() && expected != valueCount) {
    array.problem = "shape " + npyShapeText(shape) + " needs " + std::to_string(expected) +
                    " values, got " + std::to_string(valueCount);
  }
  array.header = npyHeader(descriptor, shape);
  array.data = data;
  array.owned = std::move(owned);
  arrays_.push_back(std::move(array));
}

void NpzWriter::addFloat32(std::string name, std::span<const float> values,
                           std::vector<std::int64_t> shape) {
  add(std::move(name), std::string(1, kNativeOrder) + "f4", bytesOf(values), values.size(),
      std::move(shape));
}
void NpzWriter::addFloat64(std::string name, std::span<const double> values,
                           std::vector<std::int64_t> shape) {
  add(std::move(name), std::string(1, kNativeOrder) + "f8", bytesOf(values), values.size(),
      std::move(shape));
}
void NpzWriter::addInt32(std::string name, std::span<const std::int32_t> values,
                         std::vector<std::int64_t> shape) {
  add(std::move(name), std::string(1, kNativeOrder) + "i4", bytesOf(values), values.size(),
      std::move(shape));
}
void NpzWriter::addInt64(std::string name, std::span<const std::int64_t> values,
                         std::vector<std::int64_t> shape) {
  add(std::move(name), std::string(1, kNativeOrder) + "i8", bytesOf(values), values.size(),
      std::move(shape));
}
void NpzWriter::addUint8(std::string name, std::span<const std::uint8_t> values,
                         std::vector<std::int64_t> shape) {
  add(std::move(name), "|u1", bytesOf(values), values.size(), std::move(shape));
}

void NpzWriter::addScalar(std::string name, double value) {
  auto owned = std::make_shared<std::string>(sizeof(double), '\0');
  std::memcpy(owned->data(), &value, sizeof(double));
  add(std::move(name), std::string(1, kNativeOrder) + "f8", *owned, 1, {}, owned);
}

void NpzWriter::addStrings(std::string name, const std::vector<std::string>& values) {
  std::size_t width = 1;  // numpy's narrowest unicode type is <U1
  for (const std::string& value : values)
    width = std::max(width, value.size());
  // UTF-32 code units, one per byte of text, padded with zeros to the common width.
  std::vector<std::uint32_t> units(values.size() * width, 0);
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (std::size_t c = 0; c < values[i].size(); ++c)
      units[i * width + c] = static_cast<unsigned char>(values[i][c]);
  }
  auto owned = std::make_shared<std::string>(reinterpret_cast<const char*>(units.data()),
                                             units.size() * sizeof(std::uint32_t));
  add(std::move(name), std::string(1, kNativeOrder) + "U" + std::to_string(width), *owned,
      values.size(), {static_cast<std::int64_t>(values.size())}, owned);
}

void NpzWriter::addString(std::string name, const std::string& value) {
  addStrings(std::move(name), {value});
  // A 0-d array: the same bytes under an empty shape.
  Array& added = arrays_.back();
  const std::string descriptor =
      std::string(1, kNativeOrder) + "U" + std::to_string(std::max<std::size_t>(1, value.size()));
  added.header = npyHeader(descriptor, {});
}

Status NpzWriter::write(const std::filesystem::path& file) const {
  const Location where{.file = file.string()};
  std::set<std::string> names;
  for (const Array& array : arrays_) {
    if (!array.problem.empty()) {
      return Status(StatusCode::InvalidArgument,
                    "array '" + array.name + "' cannot be written: " + array.problem, where);
    }
    if (array.name.empty() || !names.insert(array.name).second) {
      return Status(StatusCode::InvalidArgument,
                    array.name.empty() ? std::string("an array has no name")
                                       : "array '" + array.name + "' is given twice",
                    where);
    }
  }
  AtomicFileWriter out(file);
  int openError = 0;
  zip_t* archive = zip_open(out.temporary().c_str(), ZIP_CREATE | ZIP_TRUNCATE, &openError);
  if (archive == nullptr) {
    return Status(StatusCode::IoError, "cannot create the archive: " + libzipMessage(openError),
                  where);
  }
  const auto fail = [&](const std::string& what) {
    Status failure(StatusCode::IoError, what + ": " + zip_strerror(archive), where);
    zip_discard(archive);
    return failure;
  };
  for (const Array& array : arrays_) {
    // The header and the (borrowed) values as one entry, without copying the values.
    const zip_buffer_fragment_t fragments[2] = {
        {reinterpret_cast<zip_uint8_t*>(const_cast<char*>(array.header.data())),
         array.header.size()},
        {reinterpret_cast<zip_uint8_t*>(const_cast<char*>(array.data.data())), array.data.size()}};
    zip_source_t* source =
        zip_source_buffer_fragment(archive, fragments, array.data.empty() ? 1 : 2, 0);
    if (source == nullptr) return fail("cannot add array '" + array.name + "'");
    const zip_int64_t index =
        zip_file_add(archive, (array.name + ".npy").c_str(), source, ZIP_FL_ENC_UTF_8);
    if (index < 0) {
      zip_source_free(source);
      return fail("cannot add array '" + array.name + "'");
    }
    if (zip_set_file_compression(archive, static_cast<zip_uint64_t>(index), ZIP_CM_STORE, 0) != 0)
      return fail("cannot store array '" + array.name + "'");
  }
  // libzip writes the whole archive here, to a file beside the temporary, then renames it.
  if (zip_close(archive) != 0) return fail("cannot write the archive");
  return out.commit(false);
}

}  // namespace segue
