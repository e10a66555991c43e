#include "io/synth/synth_config_json.h"
