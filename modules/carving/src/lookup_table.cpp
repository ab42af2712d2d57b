#include "voxcap/carving/lookup_table.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "voxcap/io/atomic_file.h"

namespace voxcap {
namespace {

// The rule that turns a projection into a pixel (Camera::pixelOf), in the cache key so that a table
// cached under another rule is built again. 2: the nearest pixel centre, centres at integers.
constexpr int kRasterRule = 2;

struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  template <typename T>
  void value(const T& v) {
    bytes(&v, sizeof(v));
  }
};

constexpr char kMagic[8] = {'V', 'X', 'L', 'U', 'T', '0', '0', '1'};

}  // namespace

std::uint64_t LookupTable::key(const Rig& rig, const VoxelGrid& grid) {
  Fnv f;
  f.value(kRasterRule);
  for (const Camera& c : rig.cameras) {
    f.value(c.width);
    f.value(c.height);
    f.bytes(c.K.data(), sizeof(double) * 9);
    f.bytes(c.dist.data(), sizeof(double) * 5);
    f.bytes(c.cam_from_world.rotation.data(), sizeof(double) * 9);
    f.bytes(c.cam_from_world.translation.data(), sizeof(double) * 3);
  }
  f.bytes(grid.origin().data(), sizeof(double) * 3);
  f.value(grid.voxelSize());
  f.value(grid.nx());
  f.value(grid.ny());
  f.value(grid.nz());
  f.value(VoxelGrid::kBlock);
  return f.h;
}

LookupTable LookupTable::build(const Rig& rig, const VoxelGrid& grid) {
  LookupTable t;
  t.grid_ = grid;
  const int nb = grid.blockCount();
  const int nc = static_cast<int>(rig.cameras.size());
  t.widths_.resize(nc);
  t.rects_.assign(nc, std::vector<BlockRect>(nb));
  t.offsets_.assign(
      nc, std::vector<std::uint16_t>(static_cast<std::size_t>(nb) * kVoxelsPerBlock, kOutside));
  t.direct_.resize(nc);
  std::vector<std::int32_t> px(kVoxelsPerBlock), py(kVoxelsPerBlock);
  for (int c = 0; c < nc; ++c) {
    const Camera& cam = rig.cameras[c];
    t.widths_[c] = cam.width;
    for (int b = 0; b < nb; ++b) {
      int x0 = cam.width, y0 = cam.height, x1 = -1, y1 = -1, inside = 0;
      for (int v = 0; v < kVoxelsPerBlock; ++v) {
        int i, j, k;
        grid.voxelOfBlock(b, v, i, j, k);
        const auto p = cam.project(grid.centre(i, j, k));
        px[v] = -1;
        if (!p || !cam.inImage(*p)) continue;
        const Eigen::Vector2i pix = Camera::pixelOf(*p);
        px[v] = pix.x();
        py[v] = pix.y();
        x0 = std::min(x0, px[v]);
        y0 = std::min(y0, py[v]);
        x1 = std::max(x1, px[v]);
        y1 = std::max(y1, py[v]);
        ++inside;
      }
      BlockRect& r = t.rects_[c][b];
      if (inside == 0) {
        r.flags = kNoneInImage;
        continue;
      }
      r.x0 = static_cast<std::int16_t>(x0);
      r.y0 = static_cast<std::int16_t>(y0);
      r.x1 = static_cast<std::int16_t>(x1 + 1);
      r.y1 = static_cast<std::int16_t>(y1 + 1);
      r.flags = inside == kVoxelsPerBlock ? kAllInImage : 0;
      if (x1 - x0 > 254 || y1 - y0 > 254) {
        r.flags |= kDirect;
        auto& d = t.direct_[c][b];
        d.resize(kVoxelsPerBlock);
        for (int v = 0; v < kVoxelsPerBlock; ++v) d[v] = px[v] < 0 ? -1 : py[v] * cam.width + px[v];
        continue;
      }
      std::uint16_t* o = &t.offsets_[c][static_cast<std::size_t>(b) * kVoxelsPerBlock];
      for (int v = 0; v < kVoxelsPerBlock; ++v)
        if (px[v] >= 0) o[v] = static_cast<std::uint16_t>((px[v] - x0) | ((py[v] - y0) << 8));
    }
  }
  return t;
}

std::size_t LookupTable::memoryBytes() const {
  std::size_t n = 0;
  for (const auto& r : rects_) n += r.size() * sizeof(BlockRect);
  for (const auto& o : offsets_) n += o.size() * sizeof(std::uint16_t);
  for (const auto& d : direct_) n += d.size() * kVoxelsPerBlock * sizeof(std::int32_t);
  return n;
}

bool LookupTable::save(const std::string& path, std::uint64_t key) const {
  AtomicFile file(path);
  {
    std::ofstream out(file.tempPath(), std::ios::binary);
    out.write(kMagic, sizeof(kMagic));
    out.write(reinterpret_cast<const char*>(&key), sizeof(key));
    const std::uint32_t nc = static_cast<std::uint32_t>(rects_.size());
    out.write(reinterpret_cast<const char*>(&nc), sizeof(nc));
    for (std::uint32_t c = 0; c < nc; ++c) {
      out.write(reinterpret_cast<const char*>(&widths_[c]), sizeof(int));
      out.write(reinterpret_cast<const char*>(rects_[c].data()),
                rects_[c].size() * sizeof(BlockRect));
      out.write(reinterpret_cast<const char*>(offsets_[c].data()),
                offsets_[c].size() * sizeof(std::uint16_t));
      const std::uint32_t nd = static_cast<std::uint32_t>(direct_[c].size());
      out.write(reinterpret_cast<const char*>(&nd), sizeof(nd));
      for (const auto& [b, pixels] : direct_[c]) {
        out.write(reinterpret_cast<const char*>(&b), sizeof(b));
        out.write(reinterpret_cast<const char*>(pixels.data()),
                  pixels.size() * sizeof(std::int32_t));
      }
    }
    if (!out) return false;
  }
  file.commit();
  return true;
}

bool LookupTable::load(const std::string& path, std::uint64_t key) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  char magic[sizeof(kMagic)];
  std::uint64_t k = 0;
  std::uint32_t nc = 0;
  in.read(magic, sizeof(magic));
  in.read(reinterpret_cast<char*>(&k), sizeof(k));
  in.read(reinterpret_cast<char*>(&nc), sizeof(nc));
  if (!in || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0 || k != key || nc > 1024) return false;
  const int nb = grid_.blockCount();
  widths_.resize(nc);
  rects_.assign(nc, std::vector<BlockRect>(nb));
  offsets_.assign(nc, std::vector<std::uint16_t>(static_cast<std::size_t>(nb) * kVoxelsPerBlock));
  direct_.assign(nc, {});
  for (std::uint32_t c = 0; c < nc; ++c) {
    in.read(reinterpret_cast<char*>(&widths_[c]), sizeof(int));
    in.read(reinterpret_cast<char*>(rects_[c].data()), rects_[c].size() * sizeof(BlockRect));
    in.read(reinterpret_cast<char*>(offsets_[c].data()),
            offsets_[c].size() * sizeof(std::uint16_t));
    std::uint32_t nd = 0;
    in.read(reinterpret_cast<char*>(&nd), sizeof(nd));
    if (!in || nd > static_cast<std::uint32_t>(nb)) return false;
    for (std::uint32_t i = 0; i < nd; ++i) {
      int b = 0;
      in.read(reinterpret_cast<char*>(&b), sizeof(b));
      if (!in || b < 0 || b >= nb) return false;
      auto& pixels = direct_[c][b];
      pixels.resize(kVoxelsPerBlock);
      in.read(reinterpret_cast<char*>(pixels.data()), pixels.size() * sizeof(std::int32_t));
    }
  }
  return static_cast<bool>(in);
}

LookupTable LookupTable::loadOrBuild(const Rig& rig, const VoxelGrid& grid,
                                     const std::string& cache_dir, bool* loaded) {
  const std::uint64_t k = key(rig, grid);
  char name[64];
  std::snprintf(name, sizeof(name), "lut-%016llx.bin", static_cast<unsigned long long>(k));
  const std::string path =
      cache_dir.empty() ? "" : (std::filesystem::path(cache_dir) / name).string();
  if (!path.empty()) {
    LookupTable t;
    t.grid_ = grid;
    if (t.load(path, k) && t.cameraCount() == static_cast<int>(rig.cameras.size())) {
      if (loaded) *loaded = true;
      return t;
    }
  }
  LookupTable t = build(rig, grid);
  if (loaded) *loaded = false;
  if (!path.empty()) {
    try {
      if (!t.save(path, k)) spdlog::warn("{}: look-up table cache could not be written", path);
    } catch (const std::exception& e) {
      spdlog::warn("look-up table cache not written: {}", e.what());
    }
  }
  return t;
}

}  // namespace voxcap
