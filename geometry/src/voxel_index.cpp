#include "voxel_index.hpp"

#include "voxel_sections.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace irk::geometry::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

namespace {

int floorDiv(int x, int d) { return x >= 0 ? x / d : -((-x + d - 1) / d); }

// The (block, cell, voxel) key of a voxel: its integer coordinates, divided by 4 and 16 rounded
// down.
std::array<int, 9> voxelKey(const Eigen::Vector3i& voxel) {
  std::array<int, 9> k;
  for (int a = 0; a < 3; ++a) {
    k[6 + a] = voxel[a];
    k[3 + a] = floorDiv(voxel[a], 4);
    k[a] = floorDiv(voxel[a], 16);
  }
  return k;
}

}  // namespace

std::vector<std::pair<std::array<int, 9>, int>> canonicalKeys(const std::vector<Eigen::Vector3d>& raw,
                                                               double resolution) {
  // (block, cell, voxel) keys, sorted so that each block's cells and each cell's voxels are runs,
  // a cell's voxels by their coordinates: the order (which decides between equidistant voxels)
  // depends on the occupied set only, not on how the map's tree was pruned or read. Equal keys (a
  // voxel twice) keep their order in `raw`.
  std::vector<std::pair<std::array<int, 9>, int>> keyed;
  if (raw.empty()) return keyed;
  // Each centre's voxel (the centre lies inside it), and the least and largest block.
  std::vector<Eigen::Vector3i> voxels(raw.size());
  std::array<int, 3> lo, hi;
  lo.fill(std::numeric_limits<int>::max());
  hi.fill(std::numeric_limits<int>::min());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      voxels[i][a] = static_cast<int>(std::floor(raw[i][a] / resolution));
      lo[a] = std::min(lo[a], floorDiv(voxels[i][a], 16));
      hi[a] = std::max(hi[a], floorDiv(voxels[i][a], 16));
    }
  }
  bool packable = true;
  for (int a = 0; a < 3; ++a) packable = packable && static_cast<long long>(hi[a]) - lo[a] < (1LL << 17);
  keyed.resize(raw.size());
  if (!packable) {  // blocks spread past 2¹⁷ a side (2²¹ voxels): the nine numbers sorted
    for (std::size_t i = 0; i < raw.size(); ++i) keyed[i] = {voxelKey(voxels[i]), static_cast<int>(i)};
    std::sort(keyed.begin(), keyed.end());
    return keyed;
  }
  // One word that sorts as the nine numbers do: the block less the least one (17 bits an axis),
  // then the cell in its block and the voxel in its cell (2 bits an axis each).
  std::vector<std::pair<std::uint64_t, int>> packed(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const std::array<int, 9> k = voxelKey(voxels[i]);
    std::uint64_t word = 0;
    for (int a = 0; a < 3; ++a) word = (word << 17) | static_cast<std::uint64_t>(k[a] - lo[a]);
    for (int a = 0; a < 3; ++a) word = (word << 2) | static_cast<std::uint64_t>(k[3 + a] - 4 * k[a]);
    for (int a = 0; a < 3; ++a) word = (word << 2) | static_cast<std::uint64_t>(k[6 + a] - 4 * k[3 + a]);
    packed[i] = {word, static_cast<int>(i)};
  }
  std::sort(packed.begin(), packed.end());
  for (std::size_t n = 0; n < packed.size(); ++n) {
    keyed[n] = {voxelKey(voxels[static_cast<std::size_t>(packed[n].second)]), packed[n].second};
  }
  return keyed;
}

void VoxelIndex::build(const OccupancyMap& map) {
  resolution = map.resolution();
  cell = 4.0 * resolution;
  const std::vector<Eigen::Vector3d> raw = map.occupiedCentres();
  const std::vector<std::pair<std::array<int, 9>, int>> keyed = canonicalKeys(raw, resolution);
  xs.clear();
  ys.clear();
  zs.clear();
  cells.clear();
  blocks.clear();
  xs.reserve(keyed.size());
  ys.reserve(keyed.size());
  zs.reserve(keyed.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    const auto& k = keyed[i].first;
    const bool new_block = i == 0 || !std::equal(k.begin(), k.begin() + 3, keyed[i - 1].first.begin());
    const bool new_cell = new_block || !std::equal(k.begin() + 3, k.begin() + 6, keyed[i - 1].first.begin() + 3);
    if (new_block) {
      blocks.push_back({(Eigen::Vector3d(k[0], k[1], k[2]).array() + 0.5) * 4.0 * cell,
                        static_cast<int>(cells.size()), static_cast<int>(cells.size())});
    }
    if (new_cell) {
      cells.push_back({(Eigen::Vector3d(k[3], k[4], k[5]).array() + 0.5) * cell, static_cast<int>(i),
                       static_cast<int>(i)});
      blocks.back().end = static_cast<int>(cells.size());
    }
    const Eigen::Vector3f centre = raw[keyed[i].second].cast<float>();
    xs.push_back(centre.x());
    ys.push_back(centre.y());
    zs.push_back(centre.z());
    cells.back().end = static_cast<int>(i + 1);
  }
  candidates.clear();
  // Tight spheres: the centroid of each cell's voxels and the farthest of them.
  for (Group& g : cells) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int v = g.begin; v < g.end; ++v) mean += centre(v).cast<double>();
    g.centre = mean / static_cast<double>(g.end - g.begin);
    for (int v = g.begin; v < g.end; ++v) g.radius = std::max(g.radius, (centre(v).cast<double>() - g.centre).norm());
  }
  candidates.reserve(cells.size());
  ordered.resize(cells.size());
  bands.resize(cells.size());
}

namespace {

using Best = SectionBest;

// The traversal both queries share: cells bounded by their distance to the capsule a–b of radius
// r (a lower bound for any shape inside it), nearest bands first; `measure(centre, core2, best,
// best_core2)` (CapsuleMeasure, HullMeasure) measures a voxel for its section, called only when
// it is nearer than the section's best by the squared core distance (or as near and first in the
// index). `measure` may only lower best.distance.
template <class Measure>
int querySectionsWith(VoxelIndex& index, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius,
                      const Eigen::Isometry3d& X, double reach, int sections, double thinning, SectionWitness* out,
                      int& voxels_visited, const Measure& measure) {
  const Eigen::Isometry3d Xinv = X.inverse();
  const Eigen::Vector3d a = Xinv * a_W, b = Xinv * b_W;  // the capsule in the cloud's frame
  const double half = 0.5 * index.resolution;
  Best best[16];
  float best_core2[16];
  std::fill(best_core2, best_core2 + 16, std::numeric_limits<float>::infinity());
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double inv_len2 = len2 > 0 ? 1.0 / len2 : 0.0;
  const AxisFloats axis(a, ab, sections);
  constexpr int kChunk = 64;  // a cell's 4×4×4 voxels
  float core2_of[kChunk];
  int section_of[kChunk];
  // Per section, the index of its voxel: of two at the same distance, the one first in the index
  // wins, whatever the order the cells are visited in.
  int best_voxel[16];
  std::fill(best_voxel, best_voxel + 16, std::numeric_limits<int>::max());
  auto closest = [&](const Eigen::Vector3d& p, double& u) {
    u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return a + u * ab;
  };
  // Cells that may hold a voxel within reach, nearest first.
  const double cell_half_diagonal = 0.5 * std::sqrt(3.0) * index.cell;
  const double block_half_diagonal = 4.0 * cell_half_diagonal;
  auto& candidates = index.candidates;
  candidates.clear();
  for (const VoxelIndex::Group& block : index.blocks) {
    double u;
    if ((block.centre - closest(block.centre, u)).norm() - block_half_diagonal - radius - half >
        reach) {
      continue;
    }
    // Cells by the lower bound of their voxels' distances (centre distance − their radius).
    for (int j = block.begin; j < block.end; ++j) {
      const Eigen::Vector3d& centre = index.cells[j].centre;
      const double u_c = len2 > 0 ? std::clamp((centre - a).dot(ab) * inv_len2, 0.0, 1.0) : 0.0;
      const double lower = (centre - (a + u_c * ab)).norm() - index.cells[j].radius - radius - half;
      if (lower <= reach) candidates.emplace_back(lower, j);
    }
  }
  // Nearest first, by a counting sort into distance bands (cheaper than sorting: the order only
  // needs to be good enough for the bounds below to stop early).
  constexpr int kBands = 32;
  int band_start[kBands + 1] = {0};
  // Bands of the lower bound over [−(reach of a cell), query distance].
  const double low_end = -(cell_half_diagonal + radius + half);
  const double band_width = (reach - low_end) / kBands;
  auto bandOf = [&](double lower) {
    return std::clamp(static_cast<int>((lower - low_end) / band_width), 0, kBands - 1);
  };
  auto& bands = index.bands;
  for (std::size_t n = 0; n < candidates.size(); ++n) {
    bands[n] = bandOf(candidates[n].first);
    ++band_start[bands[n] + 1];
  }
  for (int b = 0; b < kBands; ++b) band_start[b + 1] += band_start[b];
  auto& ordered = index.ordered;
  {
    int fill[kBands];
    std::copy(band_start, band_start + kBands, fill);
    for (std::size_t n = 0; n < candidates.size(); ++n) ordered[fill[bands[n]]++] = candidates[n];
  }
  const double inv_length = len2 > 0 ? 1.0 / std::sqrt(len2) : 0.0;
  int band = 0;
  for (int n = 0; n < static_cast<int>(candidates.size()); ++n) {
    const auto& [lower, j] = ordered[n];
    while (n >= band_start[band + 1]) ++band;
    double worst = -kInf;
    for (int s = 0; s < sections; ++s) worst = std::max(worst, best[s].distance);
    // Cells come in bands: once a whole band starts beyond every best, no later cell can improve.
    const double band_lower = low_end + band * band_width;
    if (band_lower > std::min(worst, reach)) break;
    if (lower > std::min(worst, reach)) continue;
    // Only the sections this cell projects onto can improve.
    double u_c;
    closest(index.cells[j].centre, u_c);
    // Its voxels lie within its radius of its centre, so their u within this of u_c.
    const double du = len2 > 0 ? index.cells[j].radius * inv_length : 1.0;
    const int s_lo = std::clamp(static_cast<int>((u_c - du) * sections), 0, sections - 1);
    const int s_hi = std::clamp(static_cast<int>((u_c + du) * sections), 0, sections - 1);
    double local = -kInf;
    for (int s = s_lo; s <= s_hi; ++s) local = std::max(local, best[s].distance);
    if (lower > std::min(local, reach)) continue;
    // Squared core distances here; a section's best is kept as its squared core distance too.
    // The cell's squared core distances and sections in one vectorisable pass (coordinates in
    // separate arrays), then the comparisons.
    const int begin = index.cells[j].begin, count = index.cells[j].end - begin;
    voxels_visited += count;
    for (int first = 0; first < count; first += kChunk) {
      const int length = std::min(kChunk, count - first);
      const int at = begin + first;
      axisCore2(axis, index.xs.data() + at, index.ys.data() + at, index.zs.data() + at, length, sections, core2_of,
                section_of);
      for (int v = 0; v < length; ++v) {
        const int s = section_of[v], voxel = begin + first + v;
        if (core2_of[v] < best_core2[s] || (core2_of[v] == best_core2[s] && voxel < best_voxel[s])) {
          measure(index.centre(voxel), core2_of[v], best[s], best_core2[s]);
          best_voxel[s] = voxel;
        }
      }
    }
  }
  return keepSections(best, sections, reach, thinning, X, out);
}

}  // namespace

int querySections(VoxelIndex& index, const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius,
                  const Eigen::Isometry3d& X, double reach, int sections, double thinning, SectionWitness* out,
                  int& voxels_visited) {
  const Eigen::Isometry3d Xinv = X.inverse();
  const Eigen::Vector3d a = Xinv * a_W, ab = Xinv * b_W - a;
  const CapsuleMeasure measure(a, ab, radius, 0.5 * index.resolution);
  return querySectionsWith(index, a_W, b_W, radius, X, reach, sections, thinning, out, voxels_visited, measure);
}

int querySectionsHull(VoxelIndex& index, const HullDistance& hull, const Eigen::Isometry3d& X_link,
                      const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius, const Eigen::Isometry3d& X,
                      double reach, int sections, double thinning, SectionWitness* out, int& voxels_visited) {
  // Voxel centres to the link frame: X_link⁻¹ X.
  const HullMeasure measure(hull, X_link.inverse() * X, radius, 0.5 * index.resolution);
  return querySectionsWith(index, a_W, b_W, radius, X, reach, sections, thinning, out, voxels_visited, measure);
}

}  // namespace irk::geometry::detail
