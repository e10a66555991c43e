#include "core/evaluation/recording_split.h"

#include <cmath>
#include <map>
#include <numeric>

#include "core/util/random.h"

namespace tessera::evaluation {

std::vector<bool> SplitRecordingsByPerson(const std::vector<std::vector<std::string>>& persons,
                                          double test_share, uint64_t seed) {
  const size_t n = persons.size();
  std::map<std::string, int> total, in_test;
  for (const auto& list : persons)
    for (const std::string& p : list) ++total[p];
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  Rng rng(seed);
  for (size_t i = n; i > 1; --i)
    std::swap(order[i - 1], order[static_cast<size_t>(rng.Index(static_cast<int>(i)))]);
  const auto wanted = static_cast<size_t>(std::lround(test_share * static_cast<double>(n)));
  std::vector<bool> test(n, false);
  size_t tested = 0;
  for (const size_t r : order) {
    if (tested >= wanted) break;
    bool fits = true;
    for (const std::string& p : persons[r]) {
      const int limit = static_cast<int>(std::ceil(test_share * total[p]));
      const bool keeps_training = total[p] == 1 || in_test[p] + 1 < total[p];
      if (in_test[p] + 1 > limit || !keeps_training) {
        fits = false;
        break;
      }
    }
    if (!fits) continue;
    test[r] = true;
    ++tested;
    for (const std::string& p : persons[r]) ++in_test[p];
  }
  return test;
}

}  // namespace tessera::evaluation
