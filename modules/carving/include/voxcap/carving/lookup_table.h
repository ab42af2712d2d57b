#pragma once
// The paper's look-up table (Sec. 3.2): for every voxel and camera, the pixel its centre projects
// to (through the full camera model, distortion included). Built once per rig and grid, reused for
// every frame, and cached on disk keyed by a hash of both.
//
// Layout: per camera and block, the pixel rectangle the block's voxel centres fall in, and per
// voxel its offset inside that rectangle packed in 16 bits (dx | dy << 8). A block whose rectangle
// is wider than 254 pixels (a camera very close to the volume) keeps full pixel indices instead.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "voxcap/core/voxel_grid.h"

namespace voxcap {

class LookupTable {
 public:
  enum BlockFlags : std::uint8_t {
    kNoneInImage = 1,  // no voxel centre of the block projects into the image
    kAllInImage = 2,   // every voxel centre of the block projects into the image
    kDirect = 4,       // offsets not packed: see directPixels()
  };
  struct BlockRect {
    std::int16_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels [x0, x1) x [y0, y1)
    std::uint8_t flags = kNoneInImage;
  };
  static constexpr std::uint16_t kOutside = 0xFFFF;

  static LookupTable build(const Rig& rig, const VoxelGrid& grid);
  // Loads <cache_dir>/lut-<key>.bin if it matches, else builds and writes it. `loaded` tells which.
  static LookupTable loadOrBuild(const Rig& rig, const VoxelGrid& grid,
                                 const std::string& cache_dir, bool* loaded = nullptr);
  // A hash of every camera parameter and of the grid: the cache key.
  static std::uint64_t key(const Rig& rig, const VoxelGrid& grid);

  const VoxelGrid& grid() const { return grid_; }
  int cameraCount() const { return static_cast<int>(rects_.size()); }
  int imageWidth(int cam) const { return widths_[cam]; }
  const BlockRect& rect(int cam, int block) const { return rects_[cam][block]; }
  // Pixel index (y * width + x) of voxel v of block b in camera cam, or -1 outside the image.
  int pixel(int cam, int block, int v) const {
    const BlockRect& r = rects_[cam][block];
    if (r.flags & kDirect) return direct_[cam].at(block)[v];
    const std::uint16_t o = offsets_[cam][static_cast<std::size_t>(block) * kVoxelsPerBlock + v];
    if (o == kOutside) return -1;
    return (r.y0 + (o >> 8)) * widths_[cam] + r.x0 + (o & 0xFF);
  }
  std::size_t memoryBytes() const;

  static constexpr int kVoxelsPerBlock = VoxelGrid::kBlock * VoxelGrid::kBlock * VoxelGrid::kBlock;

 private:
  bool save(const std::string& path, std::uint64_t key) const;
  bool load(const std::string& path, std::uint64_t key);

  VoxelGrid grid_;
  std::vector<int> widths_;
  std::vector<std::vector<BlockRect>> rects_;        // [cam][block]
  std::vector<std::vector<std::uint16_t>> offsets_;  // [cam][block * 512 + v]
  std::vector<std::unordered_map<int, std::vector<std::int32_t>>> direct_;  // [cam] block -> pixels
};

}  // namespace voxcap
