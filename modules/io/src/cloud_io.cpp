#include "voxcap/io/cloud_io.h"

#include <pcl/io/pcd_io.h>

#include "voxcap/core/error.h"
#include "voxcap/io/atomic_file.h"

namespace voxcap {

void savePcd(const std::string& path, const LabelledCloud& cloud) {
  AtomicFile file(path);
  pcl::PCDWriter writer;
  if (cloud.empty()) {
    // PCL refuses to write an empty cloud in binary; ASCII carries the same (empty) content.
    if (writer.writeASCII(file.tempPath(), cloud) != 0) throw fileError(path, "cannot be written");
  } else if (writer.writeBinary(file.tempPath(), cloud) != 0) {
    throw fileError(path, "cannot be written");
  }
  file.commit();
}

LabelledCloud loadPcd(const std::string& path) {
  LabelledCloud cloud;
  pcl::PCDReader reader;
  if (reader.read(path, cloud) != 0) throw fileError(path, "cannot be read as a PCD file");
  return cloud;
}

}  // namespace voxcap
