#include "core/synth/sensor_model.h"
