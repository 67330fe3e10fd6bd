#include "segue/cloud/PointCloudFile.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace segue {
namespace {

std::string lowerExtension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// PCL's readers trust their input (a malformed header can crash them), so the header is
// checked here first: the fields, a point count and where the data starts.
Status checkHeader(const std::filesystem::path& file, const std::string& ext) {
  const Location where{.file = file.string()};
  std::ifstream in(file, std::ios::binary);
  std::string line;
  std::int64_t lineNumber = 0;
  bool hasXyz = false;
  std::int64_t points = -1;
  auto malformed = [&](const std::string& what) {
    return Status(StatusCode::Malformed, what, Location{.file = file.string(), .line = lineNumber});
  };
  if (ext == ".ply") {
    if (!std::getline(in, line) || line.rfind("ply", 0) != 0) {
      return Status(StatusCode::Malformed, "expected 'ply' on the first line", where);
    }
    lineNumber = 1;
    while (std::getline(in, line) && lineNumber < 10000) {
      ++lineNumber;
      std::istringstream words(line);
      std::string key, a, b;
      words >> key >> a >> b;
      if (key == "element" && a == "vertex") points = std::atoll(b.c_str());
      if (key == "property" && (b == "x" || line.find(" x") != std::string::npos)) hasXyz = true;
      if (key == "end_header") {
        if (points <= 0) return malformed("expected an 'element vertex N' with N > 0");
        if (!hasXyz) return malformed("expected x, y, z vertex properties");
        return Status::ok();
      }
    }
    return malformed("no 'end_header' line");
  }
  while (std::getline(in, line) && lineNumber < 10000) {
    ++lineNumber;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "FIELDS") {
      bool x = false, y = false, z = false;
      for (std::string field; words >> field;) {
        x = x || field == "x";
        y = y || field == "y";
        z = z || field == "z";
      }
      hasXyz = x && y && z;
    } else if (key == "POINTS") {
      words >> points;
    } else if (key == "DATA") {
      if (!hasXyz) return malformed("expected FIELDS with x, y and z");
      if (points <= 0) return malformed("expected POINTS N with N > 0");
      return Status::ok();
    } else if (key != "VERSION" && key != "SIZE" && key != "TYPE" && key != "COUNT" &&
               key != "WIDTH" && key != "HEIGHT" && key != "VIEWPOINT") {
      return malformed("unexpected header line '" + line.substr(0, 40) + "'");
    }
  }
  return malformed("no DATA line: not a PCD file");
}

}  // namespace

Result<PointCloudData> readPointCloudFile(const std::filesystem::path& file) {
  const Location where{.file = file.string()};
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    return Status(StatusCode::NotFound, "no such point cloud file", where);
  }
  const std::string ext = lowerExtension(file);
  if (ext != ".pcd" && ext != ".ply") {
    return Status(StatusCode::Unsupported, "expected a .pcd or .ply file", where);
  }
  SEGUE_RETURN_IF_ERROR(checkHeader(file, ext));
  pcl::PointCloud<pcl::PointXYZ> cloud;
  int rc = -1;
  if (ext == ".pcd") {
    pcl::PCDReader reader;
    rc = reader.read(file.string(), cloud);
  } else if (ext == ".ply") {
    pcl::PLYReader reader;
    rc = reader.read(file.string(), cloud);
  } else {
    return Status(StatusCode::Unsupported, "expected a .pcd or .ply file", where);
  }
  if (rc < 0) {
    return Status(StatusCode::Malformed,
                  "PCL could not read the file (code " + std::to_string(rc) +
                      "): expected a valid " + ext.substr(1) + " point cloud with x, y, z fields",
                  where);
  }
  PointCloudData data;
  data.width = static_cast<int>(cloud.width);
  data.height = static_cast<int>(cloud.height);
  data.storedPoints = static_cast<std::int64_t>(cloud.size());
  data.points.reserve(cloud.size());
  for (const auto& p : cloud) {
    const Eigen::Vector3f v = p.getVector3fMap();
    if (v.allFinite()) data.points.push_back(v);
  }
  return data;
}

namespace {

template <typename Cloud>
Status saveCloud(const std::filesystem::path& file, Cloud& cloud) {
  const Location where{.file = file.string()};
  cloud.width = static_cast<std::uint32_t>(cloud.size());
  cloud.height = 1;
  cloud.is_dense = true;
  const int rc = lowerExtension(file) == ".pcd" ? pcl::io::savePCDFileBinary(file.string(), cloud)
                                                : pcl::io::savePLYFileBinary(file.string(), cloud);
  if (rc < 0) return Status(StatusCode::IoError, "could not write the point cloud", where);
  return Status::ok();
}

Status checkWritable(const std::filesystem::path& file, std::size_t points) {
  const Location where{.file = file.string()};
  const std::string ext = lowerExtension(file);
  if (ext != ".pcd" && ext != ".ply") {
    return Status(StatusCode::Unsupported, "expected a .pcd or .ply file name", where);
  }
  if (points == 0) {
    return Status(StatusCode::InvalidArgument, "no points to write (the cloud is empty)", where);
  }
  return Status::ok();
}

}  // namespace

Status writePointCloudFile(const std::filesystem::path& file,
                           const std::vector<Eigen::Vector3f>& points) {
  SEGUE_RETURN_IF_ERROR(checkWritable(file, points.size()));
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.reserve(points.size());
  for (const auto& p : points)
    cloud.push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return saveCloud(file, cloud);
}

Status writePointCloudFile(const std::filesystem::path& file,
                           const std::vector<Eigen::Vector3f>& points,
                           std::span<const std::array<std::uint8_t, 3>> colours) {
  SEGUE_RETURN_IF_ERROR(checkWritable(file, points.size()));
  if (colours.size() != points.size()) {
    return Status(StatusCode::InvalidArgument,
                  std::to_string(colours.size()) + " colours for " + std::to_string(points.size()) +
                      " points",
                  Location{.file = file.string()});
  }
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  cloud.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    pcl::PointXYZRGB p(colours[i][0], colours[i][1], colours[i][2]);
    p.x = points[i].x();
    p.y = points[i].y();
    p.z = points[i].z();
    cloud.push_back(p);
  }
  return saveCloud(file, cloud);
}

}  // namespace segue
