#include "core/synth/annotators.h"
