#include "core/synth/scene.h"
