#include <decobench/deco/cost_map.h>

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace decobench::deco {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

void CheckSize(const Eigen::Vector3i& size, size_t values, const char* what) {
  if ((size.array() < 1).any()) {
    throw std::invalid_argument(fmt::format("{}: grid size must be >= 1 per axis, got {} {} {}",
                                            what, size.x(), size.y(), size.z()));
  }
  const size_t count = static_cast<size_t>(size.x()) * size.y() * size.z();
  if (values != count) {
    throw std::invalid_argument(fmt::format("{}: grid of {} x {} x {} needs {} values, got {}",
                                            what, size.x(), size.y(), size.z(), count, values));
  }
}

// One blur pass along y (axis 1) or z (axis 2) in gather form: every output row is the
// kernel-weighted sum of the flagged source rows within the radius, written once (no clearing
// pass). Rows without contributions are flagged 0; they are zeroed only when `zero_empty` is
// set and they held values before (the final pass, which is read everywhere). The inner loop is
// a plain axpy the compiler vectorises; x86-64 GCC builds also get an AVX2 clone, picked at
// load time.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void GatherRows(const float* __restrict src, const uint8_t* src_rows, float* __restrict dst,
                uint8_t* dst_rows, int nx, int ny, int nz, int axis, const float* w, int radius,
                bool zero_empty, float* __restrict acc) {
  const int n = axis == 1 ? ny : nz;
  const int row_step = axis == 1 ? 1 : ny;
  const int rows = ny * nz;
  for (int row = 0; row < rows; ++row) {
    const int c = axis == 1 ? row % ny : row / ny;
    bool any = false;
    for (int t = std::max(-radius, -c); t <= std::min(radius, n - 1 - c); ++t) {
      const int in_row = row + t * row_step;
      if (!src_rows[in_row]) continue;
      const float* s = src + static_cast<size_t>(in_row) * nx;
      const float wt = w[t];
      if (!any) {
        for (int i = 0; i < nx; ++i) acc[i] = wt * s[i];
        any = true;
      } else {
        for (int i = 0; i < nx; ++i) acc[i] += wt * s[i];
      }
    }
    float* d = dst + static_cast<size_t>(row) * nx;
    if (any) {
      std::copy(acc, acc + nx, d);
    } else if (zero_empty && dst_rows[row]) {
      std::fill(d, d + nx, 0.0f);
    }
    dst_rows[row] = any;
  }
}

// One-dimensional squared distance transform (Felzenszwalb & Huttenlocher 2012) of `f` (n
// samples, +inf = no source) with sample spacing^2 `s2`: d[q] = min_p s2 (q - p)^2 + f[p].
// Infinite samples never enter the lower envelope, so lines without sources cost one scan.
// `v` and `z` are scratch of n and n + 1 entries.
void SquaredEdt1d(const float* f, int n, double s2, float* d, int* v, double* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!(f[q] < kInf)) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -std::numeric_limits<double>::infinity();
      z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double fq = f[q] + s2 * q * q;
    double s;
    // z[0] = -inf, so the envelope never empties (k stays >= 0).
    while (true) {
      const int p = v[k];
      s = (fq - (f[p] + s2 * p * p)) / (2.0 * s2 * (q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = q - v[j];
    d[q] = static_cast<float>(s2 * dq * dq + f[v[j]]);
  }
}

// Squared EDT into `out` (resized) from the linear indices of the target voxels.
void SquaredEdtInto(const std::vector<int>& targets, const Eigen::Vector3i& size,
                    const Eigen::Vector3d& spacing, std::vector<float>& out) {
  const int nx = size.x(), ny = size.y(), nz = size.z();
  const int rows = ny * nz;
  out.assign(static_cast<size_t>(nx) * rows, kInf);
  if (targets.empty()) return;
  const int n_max = std::max({nx, ny, nz});
  std::vector<float> line(n_max), result(n_max);
  std::vector<int> v(n_max);
  std::vector<double> z(n_max + 1);

  // x: only rows holding a target become finite.
  std::vector<uint8_t> row_has(rows, 0);
  for (int t : targets) {
    out[t] = 0.0f;
    row_has[t / nx] = 1;
  }
  const double sx = spacing.x() * spacing.x();
  for (int r = 0; r < rows; ++r) {
    if (!row_has[r]) continue;
    float* row = &out[static_cast<size_t>(r) * nx];
    std::copy(row, row + nx, line.begin());
    SquaredEdt1d(line.data(), nx, sx, row, v.data(), z.data());
  }
  // y: within each z plane that has a finite row, column by column.
  const double sy = spacing.y() * spacing.y();
  std::vector<uint8_t> plane_has(nz, 0);
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny && !plane_has[k]; ++j) plane_has[k] = row_has[j + ny * k];
    if (!plane_has[k]) continue;
    float* plane = &out[static_cast<size_t>(k) * nx * ny];
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < ny; ++j) line[j] = plane[i + nx * j];
      SquaredEdt1d(line.data(), ny, sy, result.data(), v.data(), z.data());
      for (int j = 0; j < ny; ++j) plane[i + nx * j] = result[j];
    }
  }
  // z: for each y, gather the nz rows (contiguous) so that the columns stay in cache.
  const double sz = spacing.z() * spacing.z();
  std::vector<float> block(static_cast<size_t>(nx) * nz);
  for (int j = 0; j < ny; ++j) {
    for (int k = 0; k < nz; ++k) {
      const float* row = &out[(static_cast<size_t>(k) * ny + j) * nx];
      std::copy(row, row + nx, &block[static_cast<size_t>(k) * nx]);
    }
    for (int i = 0; i < nx; ++i) {
      for (int k = 0; k < nz; ++k) line[k] = block[i + static_cast<size_t>(nx) * k];
      SquaredEdt1d(line.data(), nz, sz, result.data(), v.data(), z.data());
      for (int k = 0; k < nz; ++k) out[(static_cast<size_t>(k) * ny + j) * nx + i] = result[k];
    }
  }
}

void CheckSpacing(const Eigen::Vector3d& spacing, const char* what) {
  if (!spacing.allFinite() || (spacing.array() <= 0).any()) {
    throw std::invalid_argument(
        fmt::format("{}: voxel spacing must be finite and > 0, got {} {} {}", what, spacing.x(),
                    spacing.y(), spacing.z()));
  }
}

std::vector<int> TargetList(const std::vector<uint8_t>& targets) {
  std::vector<int> list;
  for (size_t i = 0; i < targets.size(); ++i) {
    if (targets[i]) list.push_back(static_cast<int>(i));
  }
  return list;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// VoxelGrid

VoxelGrid::VoxelGrid(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper,
                     const Eigen::Vector3i& size)
    : lower_(lower), upper_(upper), size_(size) {
  if (!lower.allFinite() || !upper.allFinite()) {
    throw std::invalid_argument("CostMapOptions.lower/upper: workspace bounds must be finite");
  }
  for (int a = 0; a < 3; ++a) {
    if (!(upper[a] > lower[a])) {
      throw std::invalid_argument(
          fmt::format("CostMapOptions.upper[{}] = {} must exceed CostMapOptions.lower[{}] = {}", a,
                      upper[a], a, lower[a]));
    }
    if (size[a] < 1) {
      throw std::invalid_argument(
          fmt::format("CostMapOptions.size[{}] = {} must be >= 1 voxel", a, size[a]));
    }
  }
  voxel_size_ = (upper - lower).cwiseQuotient(size.cast<double>());
}

VoxelIndex VoxelGrid::FromLinear(int index) const {
  const int i = index % size_.x();
  const int rest = index / size_.x();
  return {i, rest % size_.y(), rest / size_.y()};
}

std::optional<VoxelIndex> VoxelGrid::VoxelOf(const Eigen::Vector3d& point) const {
  VoxelIndex v;
  for (int a = 0; a < 3; ++a) {
    const double u = (point[a] - lower_[a]) / voxel_size_[a];
    if (!(u >= 0.0 && u < size_[a])) return std::nullopt;  // also rejects NaN
    v[a] = std::min(static_cast<int>(u), size_[a] - 1);
  }
  return v;
}

VoxelIndex VoxelGrid::ClampedVoxelOf(const Eigen::Vector3d& point) const {
  VoxelIndex v;
  for (int a = 0; a < 3; ++a) {
    const double u = std::floor((point[a] - lower_[a]) / voxel_size_[a]);
    v[a] = static_cast<int>(std::clamp(u, 0.0, static_cast<double>(size_[a] - 1)));
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
// Filters and transforms

std::vector<float> GaussianKernel(double sigma, int radius) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) {
    throw std::invalid_argument(fmt::format("GaussianKernel: sigma must be > 0, got {}", sigma));
  }
  if (radius < 0) {
    throw std::invalid_argument(fmt::format("GaussianKernel: radius must be >= 0, got {}", radius));
  }
  std::vector<double> w(2 * radius + 1);
  double sum = 0.0;
  for (int t = -radius; t <= radius; ++t) {
    w[t + radius] = std::exp(-0.5 * t * t / (sigma * sigma));
    sum += w[t + radius];
  }
  std::vector<float> kernel(w.size());
  for (size_t i = 0; i < w.size(); ++i) kernel[i] = static_cast<float>(w[i] / sum);
  return kernel;
}

std::vector<float> SeparableConvolve3d(const std::vector<float>& grid, const Eigen::Vector3i& size,
                                       const std::vector<float>& kernel) {
  CheckSize(size, grid.size(), "SeparableConvolve3d");
  if (kernel.size() % 2 != 1) {
    throw std::invalid_argument(
        fmt::format("SeparableConvolve3d: kernel length must be odd, got {}", kernel.size()));
  }
  const int r = static_cast<int>(kernel.size() / 2);
  const Eigen::Vector3i stride(1, size.x(), size.x() * size.y());
  std::vector<float> in = grid, out(grid.size());
  for (int axis = 0; axis < 3; ++axis) {
    std::fill(out.begin(), out.end(), 0.0f);
    for (int k = 0; k < size.z(); ++k) {
      for (int j = 0; j < size.y(); ++j) {
        for (int i = 0; i < size.x(); ++i) {
          const VoxelIndex v(i, j, k);
          const int index = i + size.x() * (j + size.y() * k);
          double sum = 0.0;
          for (int t = -r; t <= r; ++t) {
            const int c = v[axis] + t;
            if (c < 0 || c >= size[axis]) continue;
            sum += kernel[t + r] * in[index + t * stride[axis]];
          }
          out[index] = static_cast<float>(sum);
        }
      }
    }
    std::swap(in, out);
  }
  return in;
}

std::vector<float> SquaredDistanceTransform(const std::vector<uint8_t>& targets,
                                            const Eigen::Vector3i& size,
                                            const Eigen::Vector3d& spacing) {
  CheckSize(size, targets.size(), "SquaredDistanceTransform");
  CheckSpacing(spacing, "SquaredDistanceTransform");
  std::vector<float> out;
  SquaredEdtInto(TargetList(targets), size, spacing, out);
  return out;
}

std::vector<float> EuclideanDistanceTransform(const std::vector<uint8_t>& targets,
                                              const Eigen::Vector3i& size,
                                              const Eigen::Vector3d& spacing) {
  CheckSize(size, targets.size(), "EuclideanDistanceTransform");
  CheckSpacing(spacing, "EuclideanDistanceTransform");
  std::vector<float> out;
  SquaredEdtInto(TargetList(targets), size, spacing, out);
  for (float& d : out) d = std::sqrt(d);
  return out;
}

std::vector<int32_t> SubtreeGeomIds(const mjModel* model, int body_id) {
  if (body_id < 0 || body_id >= model->nbody) {
    throw std::invalid_argument(fmt::format(
        "SubtreeGeomIds: body id {} is not in the model (0..{})", body_id, model->nbody - 1));
  }
  // MuJoCo orders bodies so that every parent precedes its children.
  std::vector<uint8_t> inside(model->nbody, 0);
  for (int b = 0; b < model->nbody; ++b) {
    inside[b] = b == body_id || (b > 0 && inside[model->body_parentid[b]]);
  }
  std::vector<int32_t> geoms;
  for (int g = 0; g < model->ngeom; ++g) {
    if (inside[model->geom_bodyid[g]]) geoms.push_back(g);
  }
  return geoms;
}

Eigen::Matrix3Xf FuseObstaclePoints(const std::vector<render::CameraFrame>& frames,
                                    const std::vector<int32_t>& excluded_geoms) {
  int32_t max_id = -1;
  for (int32_t g : excluded_geoms) max_id = std::max(max_id, g);
  std::vector<uint8_t> excluded(max_id + 1, 0);
  for (int32_t g : excluded_geoms) {
    if (g >= 0) excluded[g] = 1;
  }
  std::vector<render::PointCloud> clouds;
  clouds.reserve(frames.size());
  int total = 0;
  for (const render::CameraFrame& frame : frames) {
    if (!excluded_geoms.empty() &&
        static_cast<int>(frame.segmentation.size()) != frame.pixel_count()) {
      throw std::invalid_argument(fmt::format(
          "FuseObstaclePoints: camera '{}' has no segmentation channel, so the excluded geoms "
          "(robot, held object) cannot be removed; render it with segmentation",
          frame.name));
    }
    clouds.push_back(render::WorldPointCloud(frame, !excluded_geoms.empty()));
    total += clouds.back().size();
  }
  Eigen::Matrix3Xf points(3, total);
  int n = 0;
  for (const render::PointCloud& cloud : clouds) {
    for (int c = 0; c < cloud.size(); ++c) {
      if (!cloud.geom_ids.empty()) {
        const int32_t g = cloud.geom_ids[c];
        if (g >= 0 && g <= max_id && excluded[g]) continue;
      }
      points.col(n++) = cloud.points.col(c);
    }
  }
  points.conservativeResize(3, n);
  return points;
}

// ---------------------------------------------------------------------------------------------
// CostMap

CostMap::CostMap(const CostMapOptions& options)
    : options_(options), grid_(options.lower, options.upper, options.size) {
  if (!(options.obstacle_sigma_voxels > 0.0) || !std::isfinite(options.obstacle_sigma_voxels)) {
    throw std::invalid_argument(fmt::format(
        "CostMapOptions.obstacle_sigma_voxels must be > 0, got {}", options.obstacle_sigma_voxels));
  }
  if (!(options.kernel_radius_sigmas >= 0.0) || !std::isfinite(options.kernel_radius_sigmas)) {
    throw std::invalid_argument(fmt::format(
        "CostMapOptions.kernel_radius_sigmas must be >= 0, got {}", options.kernel_radius_sigmas));
  }
  if (!std::isfinite(options.target_weight) || !std::isfinite(options.obstacle_weight) ||
      options.target_weight < 0.0 || options.obstacle_weight < 0.0) {
    throw std::invalid_argument(fmt::format(
        "CostMapOptions.target_weight ({}) and obstacle_weight ({}) must be finite and >= 0",
        options.target_weight, options.obstacle_weight));
  }
  const int radius =
      static_cast<int>(std::ceil(options.kernel_radius_sigmas * options.obstacle_sigma_voxels));
  kernel_ = GaussianKernel(options.obstacle_sigma_voxels, radius);
  const size_t n = grid_.count();
  const size_t rows = static_cast<size_t>(grid_.size().y()) * grid_.size().z();
  occupancy_.assign(n, 0);
  pass_x_.assign(n, 0.0f);
  pass_y_.assign(n, 0.0f);
  obstacle_.assign(n, 0.0f);
  rows_x_.assign(rows, 0);
  rows_y_.assign(rows, 0);
  rows_z_.assign(rows, 0);
  // Target distance 0 everywhere until SetTargets (single-target mode, zero tables).
  single_target_ = true;
  for (int a = 0; a < 3; ++a) axis_sq_[a].assign(grid_.size()[a], 0.0f);
  target_mask_.assign(n, 0);
}

void CostMap::SetObstacles(const Eigen::Matrix3Xf& points) {
  for (int index : occupied_) occupancy_[index] = 0;
  occupied_.clear();
  points_inside_ = 0;
  mask_radius_ = Eigen::Vector3i::Constant(-1);
  const Eigen::Vector3f lower = grid_.lower().cast<float>();
  const Eigen::Vector3f inv = grid_.voxel_size().cwiseInverse().cast<float>();
  const Eigen::Vector3i& size = grid_.size();
  for (int c = 0; c < points.cols(); ++c) {
    const Eigen::Vector3f u = (points.col(c) - lower).cwiseProduct(inv);
    // Written so that NaN compares false and is dropped.
    if (!(u.x() >= 0 && u.y() >= 0 && u.z() >= 0 && u.x() < size.x() && u.y() < size.y() &&
          u.z() < size.z())) {
      continue;
    }
    ++points_inside_;
    const VoxelIndex v(std::min(static_cast<int>(u.x()), size.x() - 1),
                       std::min(static_cast<int>(u.y()), size.y() - 1),
                       std::min(static_cast<int>(u.z()), size.z() - 1));
    const int index = grid_.Linear(v);
    if (!occupancy_[index]) {
      occupancy_[index] = 1;
      occupied_.push_back(index);
    }
  }
  Blur();
  obstacle_weight_ = static_cast<float>(options_.obstacle_weight) * obstacle_scale_;
}

void CostMap::SetObstaclesFromFrames(const std::vector<render::CameraFrame>& frames,
                                     const std::vector<int32_t>& excluded_geoms) {
  SetObstacles(FuseObstaclePoints(frames, excluded_geoms));
}

void CostMap::Blur() {
  const int nx = grid_.size().x(), ny = grid_.size().y(), nz = grid_.size().z();
  const int rows = ny * nz;
  const int radius = static_cast<int>(kernel_.size() / 2);
  const float* w = kernel_.data() + radius;  // w[t], t in [-radius, radius]

  // x: rows holding occupied voxels get the kernel scattered around each of them, in column
  // order (so the float sums do not depend on the order of the points).
  std::fill(rows_x_.begin(), rows_x_.end(), 0);
  for (int index : occupied_) rows_x_[index / nx] = 1;
  for (int row = 0; row < rows; ++row) {
    if (!rows_x_[row]) continue;
    const uint8_t* occupied = &occupancy_[static_cast<size_t>(row) * nx];
    float* dst = &pass_x_[static_cast<size_t>(row) * nx];
    std::fill(dst, dst + nx, 0.0f);
    for (int i = 0; i < nx; ++i) {
      if (!occupied[i]) continue;
      for (int t = std::max(-radius, -i); t <= std::min(radius, nx - 1 - i); ++t)
        dst[i + t] += w[t];
    }
  }
  // y, then z.
  std::vector<float> acc(nx);
  GatherRows(pass_x_.data(), rows_x_.data(), pass_y_.data(), rows_y_.data(), nx, ny, nz, 1, w,
             radius, false, acc.data());
  GatherRows(pass_y_.data(), rows_y_.data(), obstacle_.data(), rows_z_.data(), nx, ny, nz, 2, w,
             radius, true, acc.data());
  float max_value = 0.0f;
  for (int r = 0; r < rows; ++r) {
    if (!rows_z_[r]) continue;
    const float* row = &obstacle_[static_cast<size_t>(r) * nx];
    for (int i = 0; i < nx; ++i) max_value = std::max(max_value, row[i]);
  }
  obstacle_scale_ = max_value > 0.0f ? 1.0f / max_value : 0.0f;
}

void CostMap::SetTargets(const std::vector<Eigen::Vector3d>& targets) {
  if (targets.empty()) throw std::invalid_argument("CostMap::SetTargets: no target given");
  std::vector<VoxelIndex> voxels;
  bool clamped = false;
  for (const Eigen::Vector3d& t : targets) {
    if (!t.allFinite()) {
      throw std::invalid_argument("CostMap::SetTargets: a target position is not finite");
    }
    clamped = clamped || !grid_.VoxelOf(t).has_value();
    voxels.push_back(grid_.ClampedVoxelOf(t));
  }
  SetTargetVoxels(voxels);
  targets_clamped_ = clamped;
}

void CostMap::SetTargetVoxels(const std::vector<VoxelIndex>& targets) {
  if (targets.empty()) throw std::invalid_argument("CostMap::SetTargetVoxels: no target given");
  for (const VoxelIndex& v : targets) {
    if (!grid_.Contains(v)) {
      throw std::invalid_argument(fmt::format(
          "CostMap::SetTargetVoxels: voxel ({}, {}, {}) is outside the {} x {} x {} grid", v.x(),
          v.y(), v.z(), grid_.size().x(), grid_.size().y(), grid_.size().z()));
    }
  }
  for (const VoxelIndex& v : target_voxels_) target_mask_[grid_.Linear(v)] = 0;
  target_voxels_.clear();
  std::vector<int> list;
  for (const VoxelIndex& v : targets) {
    const int index = grid_.Linear(v);
    if (target_mask_[index]) continue;
    target_mask_[index] = 1;
    target_voxels_.push_back(v);
    list.push_back(index);
  }
  targets_clamped_ = false;
  float max_sq = 0.0f;
  single_target_ = list.size() == 1;
  if (single_target_) {
    // d^2 = dx^2 + dy^2 + dz^2 separately per axis; the farthest voxel is a corner.
    const VoxelIndex t = target_voxels_.front();
    for (int a = 0; a < 3; ++a) {
      const double h = grid_.voxel_size()[a];
      axis_sq_[a].resize(grid_.size()[a]);
      for (int c = 0; c < grid_.size()[a]; ++c) {
        axis_sq_[a][c] = static_cast<float>((c - t[a]) * h * (c - t[a]) * h);
      }
      max_sq += std::max(axis_sq_[a].front(), axis_sq_[a].back());
    }
  } else {
    SquaredEdtInto(list, grid_.size(), grid_.voxel_size(), target_sq_);
    max_sq = *std::max_element(target_sq_.begin(), target_sq_.end());
  }
  target_scale_ = max_sq > 0.0f ? 1.0f / std::sqrt(max_sq) : 0.0f;
  target_weight_ = static_cast<float>(options_.target_weight) * target_scale_;
}

std::vector<float> CostMap::CostGrid() const {
  std::vector<float> cost(grid_.count());
  for (size_t i = 0; i < cost.size(); ++i) {
    cost[i] = target_weight_ * std::sqrt(TargetSq(grid_.FromLinear(static_cast<int>(i)))) +
              obstacle_weight_ * obstacle_[i];
  }
  return cost;
}

const std::vector<uint8_t>& CostMap::ClearanceMask(const Eigen::Vector3i& radius) {
  if ((radius.array() < 0).any()) {
    throw std::invalid_argument(
        fmt::format("CostMap::ClearanceMask: radius must be >= 0 voxels, got {} {} {}", radius.x(),
                    radius.y(), radius.z()));
  }
  if (radius == mask_radius_) return mask_;
  const int nx = grid_.size().x(), ny = grid_.size().y(), nz = grid_.size().z();
  const int rows = ny * nz;
  if (mask_.empty()) {
    for (auto* buffer : {&mask_x_, &mask_y_, &mask_}) buffer->assign(grid_.count(), 0);
    for (auto* flags : {&mask_rows_x_, &mask_rows_y_, &mask_rows_}) flags->assign(rows, 0);
  }
  // Clear only the rows the previous mask touched.
  for (auto [buffer, flags] :
       {std::pair{&mask_x_, &mask_rows_x_}, std::pair{&mask_y_, &mask_rows_y_},
        std::pair{&mask_, &mask_rows_}}) {
    for (int r = 0; r < rows; ++r) {
      if (!(*flags)[r]) continue;
      std::fill_n(&(*buffer)[static_cast<size_t>(r) * nx], nx, 0);
      (*flags)[r] = 0;
    }
  }
  for (int index : occupied_) {
    const int row = index / nx;
    const int i = index - row * nx;
    uint8_t* line = &mask_x_[static_cast<size_t>(row) * nx];
    std::fill(line + std::max(0, i - radius.x()), line + std::min(nx - 1, i + radius.x()) + 1, 1);
    mask_rows_x_[row] = 1;
  }
  // y then z: every non-empty row ORs itself into the rows within the radius.
  auto spread = [&](const std::vector<uint8_t>& src, const std::vector<uint8_t>& src_rows,
                    std::vector<uint8_t>& dst, std::vector<uint8_t>& dst_rows, int axis) {
    const int r = radius[axis];
    const int n = axis == 1 ? ny : nz;
    const int row_step = axis == 1 ? 1 : ny;
    for (int row = 0; row < rows; ++row) {
      if (!src_rows[row]) continue;
      const int c = axis == 1 ? row % ny : row / ny;
      const uint8_t* s = &src[static_cast<size_t>(row) * nx];
      for (int t = std::max(-r, -c); t <= std::min(r, n - 1 - c); ++t) {
        const int out_row = row + t * row_step;
        uint8_t* d = &dst[static_cast<size_t>(out_row) * nx];
        for (int i = 0; i < nx; ++i) d[i] |= s[i];
        dst_rows[out_row] = 1;
      }
    }
  };
  spread(mask_x_, mask_rows_x_, mask_y_, mask_rows_y_, 1);
  spread(mask_y_, mask_rows_y_, mask_, mask_rows_, 2);
  mask_radius_ = radius;
  return mask_;
}

}  // namespace decobench::deco
