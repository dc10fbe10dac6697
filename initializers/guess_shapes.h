#pragma once
// Moved to planning/guess_shapes.h (docs/architecture.md). Kept so that plugins
// written against the earlier layout still compile; new code includes planning/.
#include "planning/guess_shapes.h"
