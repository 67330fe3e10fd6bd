#include "segue/analysis/SimilarityArchive.h"

#include <algorithm>
#include <vector>

#include "segue/util/NpzWriter.h"

namespace segue {
namespace {

// The first frame and the frame count of each of `cells` blocks of `block` frames.
void blockFrames(std::int64_t cells, std::int64_t block, std::int64_t frames,
                 std::int64_t firstFrame, std::vector<std::int64_t>& first,
                 std::vector<std::int64_t>& count) {
  for (std::int64_t cell = 0; cell < cells; ++cell) {
    const std::int64_t begin = cell * block;
    first.push_back(firstFrame + begin);
    count.push_back(std::max<std::int64_t>(0, std::min(block, frames - begin)));
  }
}

}  // namespace

Status writeSimilarityArchive(const SimilarityArchive& archive, const std::filesystem::path& file) {
  std::vector<std::int64_t> rowFirst;
  std::vector<std::int64_t> rowCount;
  std::vector<std::int64_t> colFirst;
  std::vector<std::int64_t> colCount;
  blockFrames(archive.rows, archive.blockRows, archive.rowFrames, archive.rowFirstFrame, rowFirst,
              rowCount);
  blockFrames(archive.cols, archive.blockCols, archive.colFrames, archive.colFirstFrame, colFirst,
              colCount);
  const std::int64_t window = archive.window;

  NpzWriter npz;
  npz.addFloat32("distances", archive.distances, {archive.rows, archive.cols});
  npz.addInt64("row_frames", rowFirst, {archive.rows});
  npz.addInt64("col_frames", colFirst, {archive.cols});
  npz.addInt64("row_frame_counts", rowCount, {archive.rows});
  npz.addInt64("col_frame_counts", colCount, {archive.cols});
  npz.addInt64("window", std::span<const std::int64_t>(&window, 1), {});
  npz.addScalar("fps", archive.fps);
  npz.addString("row_capture", archive.rowCapture);
  npz.addString("col_capture", archive.colCapture);
  return npz.write(file);
}

}  // namespace segue
