#pragma once
// Moved to planning/initializer.h (docs/architecture.md). Kept so that plugins
// written against the earlier layout still compile; new code includes planning/.
#include "planning/initializer.h"
