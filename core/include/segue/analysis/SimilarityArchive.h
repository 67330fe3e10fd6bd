#pragma once
// A DistMotion matrix (or its min-pooled overview) as NumPy arrays in an .npz archive
// (docs/python.md):
//   distances   float32 [R, C]  metres; NaN where a window does not fit
//   row_frames  int64   [R]     the first frame of the first capture each row stands for
//   col_frames  int64   [C]     the same for the columns and the second capture
//   row_frame_counts, col_frame_counts  int64 [R], [C]  frames each row or column covers
//                                       (1 for the full matrix; the block for an overview)
//   window      int64   scalar  DistMotion's N (windows of 2N frames)
//   fps         float64 scalar  the first capture's rate
//   row_capture, col_capture    str scalars

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "segue/util/Status.h"

namespace segue {

struct SimilarityArchive {
  std::span<const float> distances;  // rows * cols, row-major
  std::int64_t rows = 0;
  std::int64_t cols = 0;
  std::int64_t rowFrames = 0;  // frames of the first capture (rows cover them)
  std::int64_t colFrames = 0;
  std::int64_t blockRows = 1;  // frames per row (overview cell height)
  std::int64_t blockCols = 1;
  std::int64_t rowFirstFrame = 0;  // the first row's frame in its capture (a --frames range)
  std::int64_t colFirstFrame = 0;
  std::int64_t window = 0;
  double fps = 0.0;
  std::string rowCapture;
  std::string colCapture;
};

Status writeSimilarityArchive(const SimilarityArchive& archive, const std::filesystem::path& file);

}  // namespace segue
