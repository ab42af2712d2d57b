#include "voxcap/carving/sfs_stage.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "voxcap/core/voxel_grid.h"

namespace voxcap {
namespace {

// The look-up table's bytes per voxel and camera at most: one packed pixel offset.
constexpr double kTableBytesPerCellPerCamera = 2.0;

}  // namespace

void SfsStage::declareOptions(Options& options) {
  options.add("voxel_size", "voxel edge in metres", &voxel_size_, 0.02);
  options.add("min_views",
              "cameras whose silhouette must contain a voxel; 0 = every camera that has the frame "
              "(k below the camera count lets k cameras disagree)",
              &min_views_, 0);
  options.add("max_table_gb",
              "largest look-up table to build, GB: a volume and voxel_size that need more are "
              "refused before anything is allocated",
              &max_table_gb_, 4.0);
  options.add("cache", "keep the look-up table on disk under <out>/cache, keyed by rig and grid",
              &cache_, true);
}

void SfsStage::checkOptions() const {
  requirePositive("voxel_size", voxel_size_);
  if (voxel_size_ < 0.002)
    throw optionError("voxel_size", "is below 2 mm: the grid would not fit in memory");
  requireNonNegative("min_views", min_views_);
  requirePositive("max_table_gb", max_table_gb_);
}

void SfsStage::checkContext(const StageContext& context) const {
  GridLimit limit;
  limit.bytes_per_cell = kTableBytesPerCellPerCamera * context.rig.cameras.size();
  limit.max_bytes = max_table_gb_ * 1e9;
  try {
    requireGridFits(captureVolume(context.rig), voxel_size_, limit, "voxel_size");
  } catch (const Error& e) {
    throw Error("stage 'carve.sfs': " + std::string(e.what()) + " (or max_table_gb)");
  }
}

void SfsStage::prepare(const StageContext& context) {
  const Box3d volume = captureVolume(context.rig);
  const VoxelGrid grid(volume, voxel_size_);
  const auto t0 = std::chrono::steady_clock::now();
  bool loaded = false;
  table_ = std::make_unique<LookupTable>(LookupTable::loadOrBuild(
      context.rig, grid, cache_ ? context.cache_dir : std::string(), &loaded));
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  spdlog::info("carve.sfs: {}x{}x{} voxels of {} m, look-up table {} in {:.0f} ms ({:.0f} MB)",
               grid.nx(), grid.ny(), grid.nz(), voxel_size_, loaded ? "loaded from cache" : "built",
               ms, table_->memoryBytes() / 1e6);
}

Payload SfsStage::run(const Payload& input, FrameContext&) {
  const SilhouetteSet& s = std::get<SilhouetteSet>(input);
  CloudPayload out;
  out.frame = s.frame;
  out.grid = table_->grid();
  out.cloud.reset(new LabelledCloud);
  Carver(*table_).carve(s.masks, s.labelled() ? s.labels : std::vector<cv::Mat>(), min_views_,
                        *out.cloud);
  return out;
}

}  // namespace voxcap
