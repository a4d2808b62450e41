#include "dem_lite/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vibrocoat::dem {

void NeighborList::configure(const NeighborBox& box, double cutoff, int threads) {
  box_ = box;
  cutoff_ = cutoff;
  threads_ = threads;
  ncx_ = std::max(1, static_cast<int>((box.x_hi - box.x_lo) / cutoff));
  ncy_ = std::max(1, static_cast<int>((box.y_hi - box.y_lo) / cutoff));
  ncz_ = std::max(1, static_cast<int>(box.length / cutoff));
  cx_ = (box.x_hi - box.x_lo) / ncx_;
  cy_ = (box.y_hi - box.y_lo) / ncy_;
  cz_ = box.length / ncz_;
  const double reach =
      box.reach > 0 ? box.reach
                    : std::max({box.x_hi - box.x_lo, box.y_hi - box.y_lo, box.length});
  // The reach in cells on each axis: a position passes when its cell coordinate u satisfies
  // -reach_c < u < n + reach_c, which the cast to int then represents exactly.
  reach_cells_[0] = reach / cx_;
  reach_cells_[1] = reach / cy_;
  reach_cells_[2] = reach / cz_;
  for (double r : reach_cells_)
    if (!(r + std::max({ncx_, ncy_, ncz_}) < 1e9))
      throw std::invalid_argument("neighbour grid: the reach spans more cells than an int holds");
}

Unbinnable NeighborList::build(const double* x, const double* y, const double* z, int n) {
  const int ncells = ncx_ * ncy_ * ncz_;
  cell_of_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  // The cell coordinate of one axis, clamped into the grid; a refused position (the comparisons
  // are false for NaN) is never cast.
  const int cells[3] = {ncx_, ncy_, ncz_};
  auto cell = [&](int axis, double u, int& out) {
    if (!(u > -reach_cells_[axis] && u < cells[axis] + reach_cells_[axis])) return false;
    const int v = static_cast<int>(u);
    out = v < 0 ? 0 : (v >= cells[axis] ? cells[axis] - 1 : v);
    return true;
  };
  for (int i = 0; i < n; ++i) {
    const double u[3] = {(x[i] - box_.x_lo) / cx_, (y[i] - box_.y_lo) / cy_, z[i] / cz_};
    int c[3];
    for (int a = 0; a < 3; ++a)
      if (!cell(a, u[a], c[a])) return {i, a, a == 0 ? x[i] : a == 1 ? y[i] : z[i]};
    cell_of_[i] = (c[2] * ncy_ + c[1]) * ncx_ + c[0];
    ++cell_start_[cell_of_[i] + 1];
  }
  n_ = n;
  for (int c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  {
    std::vector<std::int32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (int i = 0; i < n; ++i) cell_items_[fill[cell_of_[i]]++] = i;  // ascending i per cell
  }
  scratch_.resize(n);
  const double cut2 = cutoff_ * cutoff_;
  const double length = box_.length;
  // z neighbour cells, without repeats when there are fewer than 3 cells along z.
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int i = 0; i < n; ++i) {
    auto& out = scratch_[i];
    out.clear();
    const int c = cell_of_[i];
    const int ix = c % ncx_, iy = (c / ncx_) % ncy_, iz = c / (ncx_ * ncy_);
    int zs[3], nz = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      const int cz = ((iz + dz) % ncz_ + ncz_) % ncz_;
      if (std::find(zs, zs + nz, cz) == zs + nz) zs[nz++] = cz;
    }
    for (int a = 0; a < nz; ++a)
      for (int cy = std::max(0, iy - 1); cy <= std::min(ncy_ - 1, iy + 1); ++cy)
        for (int cx = std::max(0, ix - 1); cx <= std::min(ncx_ - 1, ix + 1); ++cx) {
          const int cell = (zs[a] * ncy_ + cy) * ncx_ + cx;
          for (int k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
            const int j = cell_items_[k];
            if (j <= i) continue;
            const double dx = x[j] - x[i], dy = y[j] - y[i];
            const double dzp = periodic_delta(z[j] - z[i], length);
            if (dx * dx + dy * dy + dzp * dzp < cut2) out.push_back(j);
          }
        }
    std::sort(out.begin(), out.end());
  }
  // New CSR arrays; carry history by merging the sorted old and new partner lists of each i.
  std::vector<std::int32_t> offsets(n + 1, 0);
  for (int i = 0; i < n; ++i) offsets[i + 1] = offsets[i] + static_cast<int>(scratch_[i].size());
  std::vector<std::int32_t> partners(offsets[n]);
  std::vector<PairHistory> history(offsets[n]);
  const bool has_old = static_cast<int>(offsets_.size()) == n + 1;
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int i = 0; i < n; ++i) {
    const auto& out = scratch_[i];
    int old = has_old ? offsets_[i] : 0;
    const int old_end = has_old ? offsets_[i + 1] : 0;
    for (size_t a = 0; a < out.size(); ++a) {
      const int k = offsets[i] + static_cast<int>(a);
      partners[k] = out[a];
      while (old < old_end && partners_[old] < out[a]) ++old;
      if (old < old_end && partners_[old] == out[a]) history[k] = history_[old];
    }
  }
  offsets_ = std::move(offsets);
  partners_ = std::move(partners);
  history_ = std::move(history);
  ++builds_;
  return {};
}

void NeighborList::restore(std::vector<std::int32_t> offsets, std::vector<std::int32_t> partners,
                           std::vector<PairHistory> history, long builds) {
  offsets_ = std::move(offsets);
  partners_ = std::move(partners);
  history_ = std::move(history);
  builds_ = builds;
  n_ = static_cast<int>(offsets_.size()) - 1;
}

std::vector<std::pair<int, int>> brute_force_pairs(const double* x, const double* y,
                                                   const double* z, int n, double length,
                                                   double cutoff) {
  std::vector<std::pair<int, int>> out;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double dx = x[j] - x[i], dy = y[j] - y[i];
      const double dz = periodic_delta(z[j] - z[i], length);
      if (dx * dx + dy * dy + dz * dz < cutoff * cutoff) out.emplace_back(i, j);
    }
  return out;
}

}  // namespace vibrocoat::dem
