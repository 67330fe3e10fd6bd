#pragma once
// NumPy .npy files (format version 1.0) for matrices handed to Python: float32, little-endian
// ('<f4'), C order, 2-D. Written atomically: a temporary file beside the target is filled,
// flushed to disk and renamed, so a reader never sees half a matrix.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "segue/util/Status.h"

namespace segue {

// `values` holds rows * cols floats, row-major. NaN and infinities are written as they are.
Status writeNpyFloat32(const std::filesystem::path& file, std::span<const float> values,
                       std::int64_t rows, std::int64_t cols);

// The header alone (magic, version, length, dictionary padded to a multiple of 64 bytes).
std::string npyFloat32Header(std::int64_t rows, std::int64_t cols);

// The .npy header: magic, version 1.0, length and the dictionary, padded so the data starts on
// a multiple of 64 bytes. `descriptor` is numpy's dtype text ("<f4", "|u1", "<U12").
std::string npyHeader(std::string_view descriptor, std::span<const std::int64_t> shape);
// numpy's text of a shape: "()", "(5,)", "(2, 3)".
std::string npyShapeText(std::span<const std::int64_t> shape);

}  // namespace segue
