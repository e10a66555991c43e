#include "core/synth/raycast.h"
