#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tessera::evaluation {

// The detector's evaluation split (docs/detection.md): whole recordings go to the test side,
// about `test_share` of them, so that no frame of a test recording was seen in training, while
// each person keeps recordings on both sides where it has two or more (stratified by person).
// Recordings are visited in an order shuffled with `seed`; one goes to test while the test side
// is below its share and none of its persons would have more than `test_share` of its recordings
// (rounded up) there or be left without a training recording. Returns true per test recording.
std::vector<bool> SplitRecordingsByPerson(const std::vector<std::vector<std::string>>& persons,
                                          double test_share, uint64_t seed);

}  // namespace tessera::evaluation
