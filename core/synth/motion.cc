#include "core/synth/motion.h"
