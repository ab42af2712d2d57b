#include "voxcap/detection/extremities.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <unordered_set>

#include "voxcap/carving/components.h"
#include "voxcap/core/principal_axis.h"
#include "voxcap/detection/voxel_graph.h"

namespace voxcap {
namespace {

// A geodesic extremity's least prominence, as a fraction of the farthest voxel's distance from
// the core along the body (about 1.1 m standing): the toes of two feet that touch stand out from
// each other by more, a heel or a finger from its foot or hand by less.
constexpr double kMinProminence = 0.1;

// How far back from its tip, along the body, each extremity's joint lies, as fractions of the
// body's length head to foot (BodyDetection::length, about 1.1 times the standing height): the
// head's centre below the crown, the wrist behind the fingertips (a hand is about a tenth of the
// height long), the ankle behind the toes.
constexpr double kHeadCentreDepth = 0.06;
constexpr double kWristDepth = 0.09;
constexpr double kAnkleDepth = 0.08;
// The feet's geodesic share of that length: it sizes the head's cross-section before the length
// is known.
constexpr double kFeetShare = 0.57;
// The shins' band (splitLegs), as fractions of the farthest voxel's distance from the core: above
// the feet, below the knees.
constexpr double kShinBandLo = 0.12, kShinBandHi = 0.25;
// Two-means along a line settles in a few rounds.
constexpr int kTwoMeansIterations = 10;

// The voxels `depth` (within half a voxel) from `tip` along the body: a cross-section of the limb.
// Only those `keep` accepts, if given.
std::vector<int> slice(const VoxelGraph& graph, int tip, double depth,
                       const std::function<bool(int)>& keep = nullptr) {
  const double half = 0.5 * graph.voxelSize();
  const std::vector<double> d = graph.distancesFrom({tip}, depth + half);
  std::vector<int> out;
  for (std::size_t v = 0; v < d.size(); ++v)
    if (d[v] >= depth - half && d[v] <= depth + half && (!keep || keep(static_cast<int>(v))))
      out.push_back(static_cast<int>(v));
  return out;
}

// The middle of that cross-section; the tip itself when no voxel lies that far.
Eigen::Vector3d sliceCentre(const VoxelGraph& graph, int tip, double depth,
                            const std::function<bool(int)>& keep = nullptr) {
  const std::vector<int> s = slice(graph, tip, depth, keep);
  if (s.empty()) return graph.centre(tip);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int v : s) sum += graph.centre(v);
  return sum / static_cast<double>(s.size());
}

// Feet that touch are one peak. The shins above them stand apart: the voxels of the band from
// kShinBandLo to kShinBandHi of `farthest` above the lowest voxel, split in two along their
// widest direction, start a two-means of the voxels below the band, seen from above: each foot's
// side is the nearer of its two centres.
struct LegSides {
  Eigen::Vector2d centre[2];
  int sideOf(const Eigen::Vector3d& p) const {
    return (p.head<2>() - centre[1]).squaredNorm() < (p.head<2>() - centre[0]).squaredNorm();
  }
};

// Two-means of `points` from `sides`' centres; false when a side empties.
bool twoMeans(const std::vector<Eigen::Vector2d>& points, LegSides& sides) {
  for (int iteration = 0; iteration < kTwoMeansIterations; ++iteration) {
    Eigen::Vector2d sum[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
    int count[2] = {0, 0};
    for (const auto& p : points) {
      const int side = sides.sideOf(Eigen::Vector3d(p.x(), p.y(), 0.0));
      sum[side] += p, ++count[side];
    }
    if (!count[0] || !count[1]) return false;
    for (int k = 0; k < 2; ++k) sides.centre[k] = sum[k] / count[k];
  }
  return true;
}

std::optional<LegSides> splitLegs(const VoxelGraph& graph, double lowest, double farthest) {
  std::vector<Eigen::Vector2d> shins, feet;
  for (int v = 0; v < static_cast<int>(graph.size()); ++v) {
    const double z = graph.centre(v).z() - lowest;
    if (z < kShinBandLo * farthest)
      feet.push_back(graph.centre(v).head<2>());
    else if (z <= kShinBandHi * farthest)
      shins.push_back(graph.centre(v).head<2>());
  }
  if (shins.size() < 2 || feet.size() < 2) return std::nullopt;
  const PrincipalAxis2d across = principalAxis(shins);
  const double spread = std::sqrt(across.along);
  LegSides legs;
  legs.centre[0] = across.mean - spread * across.axis;
  legs.centre[1] = across.mean + spread * across.axis;
  if (!twoMeans(shins, legs) || !twoMeans(feet, legs)) return std::nullopt;
  return legs;
}

}  // namespace

const Extremity* BodyDetection::first(ExtremityKind kind) const {
  for (const Extremity& e : extremities)
    if (e.kind == kind) return &e;
  return nullptr;
}

BodyDetection detectExtremities(const LabelledCloud& cloud, const VoxelGrid& grid,
                                const ExtremityOptions& options) {
  if (options.coarsen > 1) {
    // The coarse grid shares the fine one's origin, so each coarse cell holds whole fine cells.
    const int f = options.coarsen;
    const double size = f * grid.voxelSize();
    const Box3d box{grid.origin(), grid.origin() + grid.voxelSize() * grid.dims().cast<double>()};
    const VoxelGrid coarse(box, size);
    std::unordered_set<std::int64_t> seen;
    LabelledCloud coarse_cloud;
    for (const VoxelPoint& v : cloud) {
      const Eigen::Vector3i c = coarse.cellOf(v);
      const std::int64_t key =
          (static_cast<std::int64_t>(c.z()) * coarse.ny() + c.y()) * coarse.nx() + c.x();
      if (!seen.insert(key).second) continue;
      const Eigen::Vector3d centre = coarse.centre(c);
      coarse_cloud.push_back(VoxelPoint(static_cast<float>(centre.x()),
                                        static_cast<float>(centre.y()),
                                        static_cast<float>(centre.z()), 0));
    }
    ExtremityOptions o = options;
    o.coarsen = 1;
    o.min_voxels = std::max(1, options.min_voxels / (f * f * f));
    return detectExtremities(coarse_cloud, coarse, o);
  }
  BodyDetection out;
  const LabelledCloud body = largestComponent(cloud, grid);
  if (static_cast<int>(body.size()) < options.min_voxels) {
    out.reason = "the largest connected part holds " + std::to_string(body.size()) +
                 " voxels, under " + std::to_string(options.min_voxels);
    return out;
  }
  if (options.volume.valid()) {
    const double edge = grid.voxelSize();
    const Box3d& box = options.volume;
    for (const VoxelPoint& v : body)
      if (v.x < box.min.x() + edge || v.y < box.min.y() + edge || v.x > box.max.x() - edge ||
          v.y > box.max.y() - edge || v.z > box.max.z() - edge) {
        out.reason = "the body reaches the edge of the carved volume: not all of it is in view";
        return out;
      }
  }
  const VoxelGraph graph(body, grid);
  const int n = static_cast<int>(graph.size());

  // The trunk: voxels at least half as deep as the deepest (torso, head, thighs; not the arms).
  // The core: the trunk voxel nearest the centroid. The deepest voxel alone sits high in the chest,
  // so near the head that the crown is nearer to it than a heel is to its toes.
  const std::vector<int> depth = graph.depths();
  const int deepest = *std::max_element(depth.begin(), depth.end());
  auto inTrunk = [&](int v) { return 2 * depth[v] >= deepest; };
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int v = 0; v < n; ++v) mean += graph.centre(v);
  mean /= n;
  int core = -1;
  for (int v = 0; v < n; ++v)
    if (inTrunk(v) && (core < 0 || (graph.centre(v) - mean).squaredNorm() <
                                       (graph.centre(core) - mean).squaredNorm()))
      core = v;
  out.core = graph.centre(core);

  // The geodesic extremities: the peaks of the distance from the core along the body that stand
  // out by a tenth of the farthest's distance.
  std::vector<int> parent(n, -1);
  std::vector<double> from_core(n, VoxelGraph::kUnreached);
  graph.lowerFrom({core}, from_core, VoxelGraph::kUnreached, &parent);
  const double farthest =
      *std::max_element(from_core.begin(), from_core.end(), [](double a, double b) {
        return (a == VoxelGraph::kUnreached ? -1 : a) < (b == VoxelGraph::kUnreached ? -1 : b);
      });
  std::vector<int> lower, upper;
  for (const VoxelGraph::Peak& p : graph.peaks(from_core, kMinProminence * farthest)) {
    // Where its path back to the core enters the trunk: above the core for the head and the hands
    // (neck, shoulders), below it for the feet (thighs) and for phantoms between the legs.
    int entry = p.voxel;
    while (!inTrunk(entry) && parent[entry] >= 0) entry = parent[entry];
    (graph.centre(entry).z() > out.core.z() ? upper : lower).push_back(p.voxel);
  }
  if (lower.empty() || upper.empty()) {
    out.reason = "found " + std::to_string(upper.size()) + " extremities above the core and " +
                 std::to_string(lower.size()) + " below, not a head and feet";
    return out;
  }
  auto farther = [&](int a, int b) { return from_core[a] > from_core[b]; };
  std::sort(lower.begin(), lower.end(), farther);
  std::sort(upper.begin(), upper.end(), farther);

  // The head: of the tips above, the one thickest a head's depth in (the farthest foot sizes it).
  const double head_depth = kHeadCentreDepth * from_core[lower[0]] / kFeetShare;
  std::vector<std::size_t> thickness;
  for (int tip : upper) thickness.push_back(slice(graph, tip, head_depth).size());
  const auto thickest = std::max_element(thickness.begin(), thickness.end()) - thickness.begin();
  const int head = upper[thickest];
  upper.erase(upper.begin() +
              thickest);  // the hands: the two farthest left (fewer where a hand touches the body)

  // The feet: the farthest tip below, and the next farthest if it lies farther along the body than
  // the head (a leg is longer than head and neck: shorter tips below are phantoms or bumps).
  // Without one, the feet touch and are one peak: split the legs.
  std::optional<LegSides> legs;
  if (lower.size() < 2 || from_core[lower[1]] <= from_core[head]) {
    double lowest = VoxelGraph::kUnreached;
    for (int v = 0; v < n; ++v) lowest = std::min(lowest, graph.centre(v).z());
    legs = splitLegs(graph, lowest, farthest);
    int foot[2] = {-1, -1};  // each side's farthest voxel below the shins' band
    if (legs)
      for (int v = 0; v < n; ++v) {
        if (graph.centre(v).z() - lowest >= kShinBandLo * farthest) continue;
        const int side = legs->sideOf(graph.centre(v));
        if (foot[side] < 0 || from_core[v] > from_core[foot[side]]) foot[side] = v;
      }
    if (foot[0] < 0 || foot[1] < 0) {
      out.reason = "one foot found, and the legs below the knees do not split in two";
      return out;
    }
    lower = {foot[0], foot[1]};
  }
  const double feet = 0.5 * (from_core[lower[0]] + from_core[lower[1]]);

  out.length = from_core[head] + feet;
  auto add = [&](int tip, ExtremityKind kind, double fraction) {
    Extremity e;
    e.kind = kind;
    e.tip = graph.centre(tip);
    e.geodesic = from_core[tip];
    e.joint = sliceCentre(graph, tip, fraction * out.length);
    out.extremities.push_back(e);
  };
  add(head, ExtremityKind::Head, kHeadCentreDepth);
  for (std::size_t k = 0; k < std::min<std::size_t>(2, upper.size()); ++k)
    add(upper[k], ExtremityKind::Hand, kWristDepth);
  for (int k = 0; k < 2; ++k) {
    add(lower[k], ExtremityKind::Foot, kAnkleDepth);
    if (legs) {
      const int side = legs->sideOf(graph.centre(lower[k]));
      out.extremities.back().joint =
          sliceCentre(graph, lower[k], kAnkleDepth * out.length,
                      [&](int v) { return legs->sideOf(graph.centre(v)) == side; });
    }
  }
  out.up = (out.extremities[0].joint - out.core).normalized();
  out.ok = true;
  return out;
}

}  // namespace voxcap
