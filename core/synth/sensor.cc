#include "core/synth/sensor.h"
