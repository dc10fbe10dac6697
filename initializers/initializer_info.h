#pragma once
// Moved to planning/initializer_info.h (docs/architecture.md). Kept so that plugins
// written against the earlier layout still compile; new code includes planning/.
#include "planning/initializer_info.h"
