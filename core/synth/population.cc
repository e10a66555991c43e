#include "core/synth/population.h"
