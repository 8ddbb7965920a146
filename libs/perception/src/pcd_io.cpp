#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"
#include "intentguide/perception/cloud.hpp"

namespace intentguide::perception {

PointCloud loadPcd(const std::string& path) {
  const std::string bytes = readWholeFile(path);
  validatePcd(bytes, path);
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  if (reader.read(path, blob) < 0) throw InputError(path, 0, "", "PCL's PCD reader rejected the file");
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2(blob, xyz);
  PointCloud out;
  out.points.reserve(xyz.size());
  for (const auto& p : xyz) out.points.emplace_back(p.x, p.y, p.z);
  out.width = xyz.width;
  out.height = xyz.height;
  return out;
}

}  // namespace intentguide::perception
