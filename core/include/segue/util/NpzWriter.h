#pragma once
// NumPy .npz archives, as numpy.savez writes them: a zip of .npy files (format 1.0, C order,
// native byte order named in each header), stored uncompressed as numpy.savez does (no time
// spent deflating matrices of noisy floats). numpy.load reads them with nothing but numpy.
// Written through AtomicFileWriter: the archive appears whole or not at all.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "segue/util/NpyWriter.h"
#include "segue/util/Status.h"

namespace segue {

class NpzWriter {
 public:
  // Numeric arrays are borrowed: `values` must outlive write(). `shape` multiplies to the
  // number of values ({} is a scalar, one value).
  void addFloat32(std::string name, std::span<const float> values, std::vector<std::int64_t> shape);
  void addFloat64(std::string name, std::span<const double> values,
                  std::vector<std::int64_t> shape);
  void addInt32(std::string name, std::span<const std::int32_t> values,
                std::vector<std::int64_t> shape);
  void addInt64(std::string name, std::span<const std::int64_t> values,
                std::vector<std::int64_t> shape);
  void addUint8(std::string name, std::span<const std::uint8_t> values,
                std::vector<std::int64_t> shape);
  // Copied: a 0-d float64 array (np.load(...)["fps"].item()).
  void addScalar(std::string name, double value);
  // Copied: a 1-d array of fixed-width unicode ('<U<longest>'), what numpy makes of a list of
  // str. Text is taken as Latin-1 bytes beyond ASCII; Segue's names are ASCII.
  void addStrings(std::string name, const std::vector<std::string>& values);
  void addString(std::string name, const std::string& value);  // a 0-d unicode array

  std::size_t arrayCount() const { return arrays_.size(); }

  // Refuses a name given twice or an array whose shape does not match its values, naming the
  // array; a write failure (full disk, unwritable folder) names the file.
  Status write(const std::filesystem::path& file) const;

 private:
  struct Array {
    std::string name;
    std::string header;
    std::string_view data;
    std::shared_ptr<const std::string> owned;  // the bytes `data` views, for copied arrays
    std::string problem;                       // set when the array cannot be written
  };
  void add(std::string name, std::string_view descriptor, std::string_view data,
           std::size_t valueCount, std::vector<std::int64_t> shape,
           std::shared_ptr<const std::string> owned = nullptr);

  std::vector<Array> arrays_;
};

}  // namespace segue
