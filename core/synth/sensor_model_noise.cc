#include "core/synth/sensor_model_noise.h"

#include <cmath>

namespace tessera::synth::detail {
const Lattice& LatticeValues() {
  static const Lattice values = [] {
    Lattice l{};
    Rng rng(0x5EED'7E57'0000'0001ull);
    for (float& x : l) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
    return l;
  }();
  return values;
}

const std::array<float, 1u << kNormalTableBits>& NormalTable() {
  static const std::array<float, 1u << kNormalTableBits> table = [] {
    std::array<float, 1u << kNormalTableBits> t{};
    std::array<double, 1u << kNormalTableBits> raw{};
    Rng rng(0x4E0F'3A11'7AB1'E000ull);
    double mean = 0.0;
    for (double& x : raw) mean += (x = rng.Normal());
    mean /= static_cast<double>(raw.size());
    double var = 0.0;
    for (double& x : raw) var += (x - mean) * (x - mean);
    const double scale = 1.0 / std::sqrt(var / static_cast<double>(raw.size()));
    for (size_t i = 0; i < raw.size(); ++i) t[i] = static_cast<float>((raw[i] - mean) * scale);
    return t;
  }();
  return table;
}

}  // namespace tessera::synth::detail
