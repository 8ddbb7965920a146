#pragma once
// A point cloud as the perception module's callers see it: no PCL types, so the runtime, the
// ROS node and the tests build without PCL headers.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace intentguide::perception {

/// Points in the sensor (camera) frame, metres. Invalid returns are NaN. An organised cloud
/// (a depth image) has width * height == points.size(); an unorganised one has height 1.
struct PointCloud {
  std::vector<Eigen::Vector3f> points;
  std::uint32_t width{0};
  std::uint32_t height{1};
  double stamp{0.0};  ///< seconds, same clock as the EE pose
};

/// Reads a PCD file (ascii, binary or binary_compressed) with x, y, z fields. The header is
/// checked first (fields, sizes, counts, data length), so a truncated or foreign file is an
/// InputError naming the file, line and field instead of reaching PCL's reader.
/// Defined in the PCL part of the module (intentguide::perception).
[[nodiscard]] PointCloud loadPcd(const std::string& path);

/// Checks a PCD header and the data length that follows it; InputError on any problem.
/// Returns the number of points. PCL-free (used by loadPcd before PCL sees the bytes).
std::size_t validatePcd(const std::string& bytes, const std::string& source);

}  // namespace intentguide::perception
