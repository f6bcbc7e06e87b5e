#pragma once
// Indices of an evenly strided subset of `samples` samples: every k-th sample, k chosen so
// that at most max_samples remain, with the last sample always kept (a stored trace ends
// where the simulation ended).

#include <algorithm>
#include <vector>

namespace ctrlsweep {

inline std::vector<int> downsample_indices(int samples, int max_samples) {
  std::vector<int> indices;
  if (samples <= 0) return indices;
  const int stride = max_samples <= 1 ? samples : std::max(1, (samples + max_samples - 2) / (max_samples - 1));
  for (int k = 0; k < samples; k += stride) indices.push_back(k);
  if (indices.back() != samples - 1) indices.push_back(samples - 1);
  return indices;
}

}  // namespace ctrlsweep
