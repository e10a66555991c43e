#pragma once

#include <filesystem>

#include "core/synth/synth_config.h"

namespace tessera {

// Reads a generator config (schemas/synth_config.schema.json). Every member is checked: unknown
// keys, wrong types and out-of-range values are an InputError naming the file and the member
// ("demo.json: 'population.persons' must be at least 1"); nothing is guessed.
synth::SynthConfig ReadSynthConfig(const std::filesystem::path& path);

}  // namespace tessera
