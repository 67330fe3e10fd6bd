#include "PointCloudSequence.h"

#include "CloudHeaderCheck.h"
#include "segue/util/AtomicFile.h"

#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>

namespace segue::plugins {
namespace {

std::string lowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

bool usable(const Eigen::Vector3f& p) {
  return p.allFinite() && p.z() > 0.0F;
}

// A sequence's frame `frame` read again, with its size checked against the sequence's first.
Result<PointCloudFrame> readSequenceFrame(const std::vector<std::filesystem::path>& files,
                                          std::int64_t frame, const Intrinsics& intrinsics) {
  if (frame < 0 || frame >= static_cast<std::int64_t>(files.size())) {
    return Status(StatusCode::InvalidArgument, "frame out of range", Location{.frame = frame});
  }
  const std::filesystem::path& file = files[static_cast<std::size_t>(frame)];
  auto cloud = readPointCloudFile(file);
  if (!cloud) return Status(cloud.status()).within(Location{.frame = frame});
  if (cloud->organised() &&
      (cloud->width != intrinsics.width || cloud->height != intrinsics.height)) {
    return Status(StatusCode::Malformed,
                  "organised cloud is " + std::to_string(cloud->width) + " x " +
                      std::to_string(cloud->height) + ", the sequence's first is " +
                      std::to_string(intrinsics.width) + " x " + std::to_string(intrinsics.height),
                  Location{.file = file.string(), .frame = frame});
  }
  return cloud;
}

// Depth of a point in whole millimetres; 0 (no reading) outside 1..65535 mm.
std::uint16_t toMillimetres(float z) {
  const double mm = std::round(static_cast<double>(z) * 1000.0);
  return mm >= 1.0 && mm <= 65535.0 ? static_cast<std::uint16_t>(mm) : 0;
}

// For each pixel of `intrinsics`, the point of `cloud` that gives its depth, or -1: an
// organised cloud of the same size pixel for pixel, any other projected (nearest wins).
std::vector<std::int64_t> pointOfEachPixel(const PointCloudFrame& cloud,
                                           const Intrinsics& intrinsics) {
  const std::size_t pixels =
      static_cast<std::size_t>(intrinsics.width) * static_cast<std::size_t>(intrinsics.height);
  std::vector<std::int64_t> owner(pixels, -1);
  if (cloud.organised() && cloud.width == intrinsics.width && cloud.height == intrinsics.height) {
    for (std::size_t i = 0; i < pixels; ++i)
      owner[i] = static_cast<std::int64_t>(i);
    return owner;
  }
  std::vector<std::uint16_t> nearest(pixels, 0);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!usable(p)) continue;
    const std::uint16_t mm = toMillimetres(p.z());
    if (mm == 0) continue;
    const Eigen::Vector2d pixel = intrinsics.project(p);
    const long u = std::lround(pixel.x()), v = std::lround(pixel.y());
    if (u < 0 || v < 0 || u >= intrinsics.width || v >= intrinsics.height) continue;
    const std::size_t at =
        static_cast<std::size_t>(v) * static_cast<std::size_t>(intrinsics.width) +
        static_cast<std::size_t>(u);
    if (nearest[at] == 0 || mm < nearest[at]) {
      nearest[at] = mm;
      owner[at] = static_cast<std::int64_t>(i);
    }
  }
  return owner;
}

class PointCloudDepthSource final : public DepthSource {
 public:
  PointCloudDepthSource(std::vector<std::filesystem::path> files, Intrinsics intrinsics)
      : files_(std::move(files)), intrinsics_(intrinsics) {}
  std::int64_t frameCount() const override { return static_cast<std::int64_t>(files_.size()); }
  Intrinsics intrinsics() const override { return intrinsics_; }
  std::string describe() const override {
    return std::to_string(files_.size()) + " point clouds in " +
           files_.front().parent_path().string();
  }
  Result<DepthFrame> read(std::int64_t frame) const override {
    auto cloud = readSequenceFrame(files_, frame, intrinsics_);
    if (!cloud) return cloud.status();
    return cloudToDepth(*cloud, intrinsics_);
  }

 private:
  std::vector<std::filesystem::path> files_;
  Intrinsics intrinsics_;
};

// The clouds' colours as images of the depth's size (each file is read again: colour is
// looked at, not computed on, and PCL reads one frame in milliseconds).
class PointCloudColourSource final : public ColourSource {
 public:
  PointCloudColourSource(std::vector<std::filesystem::path> files, Intrinsics intrinsics)
      : files_(std::move(files)), intrinsics_(intrinsics) {}
  std::int64_t frameCount() const override { return static_cast<std::int64_t>(files_.size()); }
  int width() const override { return intrinsics_.width; }
  int height() const override { return intrinsics_.height; }
  std::string describe() const override {
    return "colours of " + std::to_string(files_.size()) + " point clouds in " +
           files_.front().parent_path().string();
  }
  Result<ColourFrame> read(std::int64_t frame) const override {
    auto cloud = readSequenceFrame(files_, frame, intrinsics_);
    if (!cloud) return cloud.status();
    if (!cloud->hasColour()) {
      return Status(
          StatusCode::Malformed,
          "cloud has no colour (rgb or rgba field), the sequence's first has",
          Location{.file = files_[static_cast<std::size_t>(frame)].string(), .frame = frame});
    }
    return cloudToColour(*cloud, intrinsics_);
  }

 private:
  std::vector<std::filesystem::path> files_;
  Intrinsics intrinsics_;
};

constexpr std::uint32_t kQuietNanBits = 0x7FC00000U;

// The packed colour field (PCL's "rgb" or "rgba": 4 bytes, blue in the lowest) as 3 bytes per
// point; nothing when the cloud has neither field.
Status readColours(const pcl::PCLPointCloud2& blob, const pcl::PointCloud<pcl::PointXYZ>& cloud,
                   std::vector<std::uint8_t>& rgb) {
  const std::size_t count = cloud.points.size();
  const pcl::PCLPointField* field = nullptr;
  for (const pcl::PCLPointField& candidate : blob.fields) {
    if (candidate.name == "rgb" || candidate.name == "rgba") field = &candidate;
  }
  if (field == nullptr) return Status::ok();
  const bool fourBytes = field->datatype == pcl::PCLPointField::FLOAT32 ||
                         field->datatype == pcl::PCLPointField::UINT32 ||
                         field->datatype == pcl::PCLPointField::INT32;
  if (!fourBytes || field->count != 1 ||
      static_cast<std::size_t>(field->offset) + 4U > blob.point_step ||
      blob.data.size() < count * static_cast<std::size_t>(blob.point_step)) {
    return Status(StatusCode::Malformed,
                  "colour field '" + field->name + "' is not one packed 4-byte value per point");
  }
  rgb.resize(count * 3U);
  for (std::size_t i = 0; i < count; ++i) {
    std::uint32_t packed = 0;
    std::memcpy(&packed, blob.data.data() + i * blob.point_step + field->offset, 4);
    // PCL fills the empty cells of a PLY range grid with a float NaN, colour field included.
    if (packed == kQuietNanBits && !std::isfinite(cloud.points[i].z)) packed = 0;
    rgb[i * 3U] = static_cast<std::uint8_t>(packed >> 16U);
    rgb[i * 3U + 1U] = static_cast<std::uint8_t>(packed >> 8U);
    rgb[i * 3U + 2U] = static_cast<std::uint8_t>(packed);
  }
  return Status::ok();
}

}  // namespace

std::int64_t PointCloudFrame::finiteCount() const {
  return std::count_if(points.begin(), points.end(),
                       [](const Eigen::Vector3f& p) { return p.allFinite(); });
}

Result<PointCloudFrame> readPointCloudFile(const std::filesystem::path& file) {
  const Location where{.file = file.string()};
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    return Status(StatusCode::NotFound, "no such point cloud file", where);
  }
  const std::string extension = lowerExtension(file);
  pcl::PCLPointCloud2 blob;
  int result = -1;
  // PCL trusts headers; refuse inconsistent ones before it reads anything.
  if (extension == ".pcd") SEGUE_RETURN_IF_ERROR(checkPcdHeader(file));
  if (extension == ".ply") SEGUE_RETURN_IF_ERROR(checkPlyHeader(file));
  try {
    if (extension == ".pcd") {
      pcl::PCDReader reader;
      result = reader.read(file.string(), blob);
    } else if (extension == ".ply") {
      pcl::PLYReader reader;
      result = reader.read(file.string(), blob);
    } else {
      return Status(StatusCode::Unsupported, "point clouds must be .pcd or .ply", where);
    }
  } catch (const std::exception& thrown) {
    return Status(StatusCode::Malformed, std::string("PCL could not read it: ") + thrown.what(),
                  where);
  }
  if (result < 0) {
    return Status(StatusCode::Malformed,
                  "PCL could not read it (header or data do not follow the " + extension.substr(1) +
                      " format)",
                  where);
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  try {
    pcl::fromPCLPointCloud2(blob, cloud);
  } catch (const std::exception& thrown) {
    return Status(StatusCode::Malformed, std::string("PCL could not read it: ") + thrown.what(),
                  where);
  }
  const std::size_t count = cloud.points.size();
  if (count == 0) return Status(StatusCode::Malformed, "cloud has no points", where);
  PointCloudFrame frame;
  SEGUE_RETURN_IF_ERROR(readColours(blob, cloud, frame.rgb).within(where));
  // A single row or column is a list of points stored with a shape, not a pixel grid.
  const bool organised = cloud.height > 1 && cloud.width > 1 &&
                         static_cast<std::size_t>(cloud.width) * cloud.height == count &&
                         cloud.width <= 65536U && cloud.height <= 65536U;
  frame.width = organised ? static_cast<int>(cloud.width) : static_cast<int>(count);
  frame.height = organised ? static_cast<int>(cloud.height) : 1;
  frame.points.reserve(count);
  for (const pcl::PointXYZ& p : cloud.points)
    frame.points.emplace_back(p.x, p.y, p.z);
  return frame;
}

Result<Intrinsics> fitIntrinsics(const PointCloudFrame& cloud) {
  if (!cloud.organised()) {
    return Status(StatusCode::InvalidArgument, "an unorganised cloud has no pixel grid");
  }
  // Two independent 1-D least-squares fits: u against x/z, v against y/z.
  double su = 0, sa = 0, saa = 0, sau = 0, sv = 0, sb = 0, sbb = 0, sbv = 0;
  std::int64_t n = 0;
  for (int v = 0; v < cloud.height; ++v) {
    for (int u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p =
          cloud.points[static_cast<std::size_t>(v) * static_cast<std::size_t>(cloud.width) +
                       static_cast<std::size_t>(u)];
      if (!usable(p)) continue;
      const double a = p.x() / p.z(), b = p.y() / p.z();
      su += u;
      sa += a;
      saa += a * a;
      sau += a * u;
      sv += v;
      sb += b;
      sbb += b * b;
      sbv += b * v;
      ++n;
    }
  }
  const double count = static_cast<double>(n);
  const double denomA = count * saa - sa * sa, denomB = count * sbb - sb * sb;
  const std::string grid = std::to_string(cloud.width) + " x " + std::to_string(cloud.height);
  // Image-like and descriptor clouds (PCL stores many as organised) fail here: say what Segue
  // needs instead of which least-squares term vanished.
  const auto notFromACamera = [&](const std::string& why) {
    return Status(StatusCode::Unsupported,
                  "not a depth camera's cloud: its points do not lie on its " + grid +
                      " pixel grid as a pinhole camera sees them (" + why +
                      "). Segue opens clouds a depth camera made; for points without such a "
                      "camera, give one with --option fx=..,fy=..,cx=..,cy=..,width=..,height=..");
  };
  if (n < 3 || !(denomA > 1e-12) || !(denomB > 1e-12)) {
    return notFromACamera("too few distinct points in front of the camera");
  }
  Intrinsics k;
  k.width = cloud.width;
  k.height = cloud.height;
  k.fx = (count * sau - sa * su) / denomA;
  k.cx = (su - k.fx * sa) / count;
  k.fy = (count * sbv - sb * sv) / denomB;
  k.cy = (sv - k.fy * sb) / count;
  if (!(k.fx > 0.0) || !(k.fy > 0.0) || !k.validate()) {
    return notFromACamera("the fitted focal lengths are not positive");
  }
  return k;
}

DepthFrame cloudToDepth(const PointCloudFrame& cloud, const Intrinsics& intrinsics) {
  DepthFrame depth(intrinsics);
  const std::vector<std::int64_t> owner = pointOfEachPixel(cloud, intrinsics);
  auto pixels = depth.millimetres();
  for (std::size_t i = 0; i < owner.size(); ++i) {
    if (owner[i] < 0) continue;
    const Eigen::Vector3f& p = cloud.points[static_cast<std::size_t>(owner[i])];
    pixels[i] = usable(p) ? toMillimetres(p.z()) : 0;
  }
  return depth;
}

ColourFrame cloudToColour(const PointCloudFrame& cloud, const Intrinsics& intrinsics) {
  ColourFrame colour(intrinsics.width, intrinsics.height);
  if (!cloud.hasColour()) return colour;
  const std::vector<std::int64_t> owner = pointOfEachPixel(cloud, intrinsics);
  auto bytes = colour.rgb();
  for (std::size_t i = 0; i < owner.size(); ++i) {
    if (owner[i] < 0) continue;
    std::memcpy(bytes.data() + i * 3U, cloud.rgb.data() + static_cast<std::size_t>(owner[i]) * 3U,
                3);
  }
  return colour;
}

Result<Capture> openPointCloudSequence(std::vector<std::filesystem::path> files,
                                       const PointCloudSequenceOptions& options, std::string name,
                                       std::size_t cacheBytes) {
  if (files.empty()) return Status(StatusCode::NotFound, "no point cloud files");
  if (!(options.fps > 0.0) || !std::isfinite(options.fps)) {
    return Status(StatusCode::InvalidArgument, "fps must be positive");
  }
  auto first = readPointCloudFile(files.front());
  if (!first) return Status(first.status()).within(Location{.frame = 0});
  Intrinsics intrinsics = Intrinsics::kinectV1();
  if (options.intrinsics) {
    intrinsics = *options.intrinsics;
  } else if (first->organised()) {
    auto fitted = fitIntrinsics(*first);
    if (!fitted) return Status(fitted.status()).within(Location{.file = files.front().string()});
    intrinsics = *fitted;
  }
  SEGUE_RETURN_IF_ERROR(intrinsics.validate());
  Capture capture(std::move(name), options.fps);
  capture.setSourcePath(files.front().parent_path());
  if (first->hasColour()) {
    capture.setColourSource(std::make_shared<PointCloudColourSource>(files, intrinsics), true);
  }
  capture.setDepthSource(std::make_shared<PointCloudDepthSource>(std::move(files), intrinsics),
                         cacheBytes);
  return capture;
}

namespace {

// PCL's writers put whatever cloud type they are given; one function for both point types.
template <typename Cloud>
int writeCloudFile(const std::filesystem::path& file, bool ply, const Cloud& cloud, bool binary) {
  if (ply) {
    pcl::PLYWriter writer;
    return writer.write(file.string(), cloud, binary, false);
  }
  pcl::PCDWriter writer;
  return binary ? writer.writeBinaryCompressed(file.string(), cloud)
                : writer.writeASCII(file.string(), cloud);
}

// Reads a cloud file just written back: it must parse and hold `points` points (a write that
// ran out of space leaves a short or broken file).
Status checkWrittenCloud(const std::filesystem::path& file, bool ply, std::size_t points) {
  pcl::PCLPointCloud2 blob;
  int rc = -1;
  // A broken file is the expected failure here: PCL's complaints would only repeat ours.
  const pcl::console::VERBOSITY_LEVEL verbosity = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  try {
    rc =
        ply ? pcl::io::loadPLYFile(file.string(), blob) : pcl::io::loadPCDFile(file.string(), blob);
  } catch (const std::exception&) {
    rc = -1;
  }
  pcl::console::setVerbosityLevel(verbosity);
  if (rc < 0) {
    return Status(StatusCode::IoError,
                  "the written cloud does not read back (a short or broken file): the disk may "
                  "be full");
  }
  const std::size_t read = static_cast<std::size_t>(blob.width) * blob.height;
  if (read != points) {
    return Status(StatusCode::IoError, "the written cloud reads back " + std::to_string(read) +
                                           " of " + std::to_string(points) +
                                           " points: the disk may be full");
  }
  return Status::ok();
}

}  // namespace

Status writeFrameCloud(const Capture& capture, const std::filesystem::path& file,
                       const CloudWriteOptions& options) {
  const Location where{.file = file.string(), .frame = options.frame};
  const std::string extension = lowerExtension(file);
  if (extension != ".pcd" && extension != ".ply") {
    return Status(StatusCode::InvalidArgument, "a point cloud file ends in .pcd or .ply", where);
  }
  if (!capture.hasDepth()) {
    return Status(StatusCode::InvalidArgument,
                  "capture '" + capture.name() + "' has no depth frames to write as a cloud",
                  where);
  }
  auto depth = capture.depthFrame(options.frame);
  if (!depth) return Status(depth.status()).within(where);
  ColourFrame colour;
  if (capture.colourRegisteredToDepth()) {
    auto read = capture.colourFrame(options.frame);
    if (!read) return Status(read.status()).within(where);
    colour = std::move(read).value();
  }
  const Intrinsics& k = (*depth)->intrinsics();
  const auto millimetres = (*depth)->millimetres();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  cloud.reserve(millimetres.size());
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const std::uint16_t mm =
          millimetres[static_cast<std::size_t>(v) * static_cast<std::size_t>(k.width) +
                      static_cast<std::size_t>(u)];
      if (mm == 0 && !options.organised) continue;
      pcl::PointXYZRGB point;
      if (mm == 0) {
        point.x = point.y = point.z = nan;
      } else {
        const Eigen::Vector3f p = k.unproject(u, v, mm * 0.001);
        point.x = p.x();
        point.y = p.y();
        point.z = p.z();
      }
      if (!colour.empty()) {
        const std::uint8_t* rgb = colour.pixelRegisteredTo(u, v, k.width, k.height);
        point.r = rgb[0];
        point.g = rgb[1];
        point.b = rgb[2];
      }
      cloud.push_back(point);
    }
  }
  if (options.organised) {
    cloud.width = static_cast<std::uint32_t>(k.width);
    cloud.height = static_cast<std::uint32_t>(k.height);
    cloud.is_dense = false;
  } else {
    cloud.width = static_cast<std::uint32_t>(cloud.size());
    cloud.height = 1;
    cloud.is_dense = true;
  }
  if (cloud.empty()) return Status(StatusCode::InvalidArgument, "the frame has no readings", where);

  std::error_code error;
  const std::filesystem::path folder = file.parent_path().empty() ? "." : file.parent_path();
  if (!std::filesystem::is_directory(folder, error)) {
    return Status(StatusCode::NotFound, "no such folder: " + folder.string(), where);
  }
  // Beside the target, checked, flushed and renamed over it once whole. PCL's ASCII writers
  // do not check their stream, so a full disk would pass as written: the file is read back and
  // must hold every point.
  AtomicFileWriter out(file);
  const bool ply = extension == ".ply";
  int result = -1;
  std::string reason = "PCL could not write the cloud";
  try {
    if (colour.empty()) {
      pcl::PointCloud<pcl::PointXYZ> plain;
      pcl::copyPointCloud(cloud, plain);
      result = writeCloudFile(out.temporary(), ply, plain, options.binary);
    } else {
      result = writeCloudFile(out.temporary(), ply, cloud, options.binary);
    }
  } catch (const std::exception& thrown) {
    result = -1;  // PCL throws on some I/O failures, returns -1 on others
    reason += std::string(": ") + thrown.what();
  }
  if (result < 0) return Status(StatusCode::IoError, reason, where);
  if (Status complete = checkWrittenCloud(out.temporary(), ply, cloud.size()); !complete) {
    return complete.within(where);
  }
  SEGUE_RETURN_IF_ERROR(out.commit(false));
  return Status::ok();
}

}  // namespace segue::plugins
