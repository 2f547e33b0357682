// A source that breaks the dependency rule on purpose (see ../../core/include/rcc/core/leaky.h).
#include "rcc/sim/world_config.h"
