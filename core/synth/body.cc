#include "core/synth/body.h"
