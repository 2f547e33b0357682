// A header that breaks the dependency rule on purpose: the include_rules check must find it
// (tests/cpp/CMakeLists.txt, include_rules_catch_a_leak). Never compiled.
#pragma once

#include <opencv2/core.hpp>
#include "rcc/sim/world.h"
