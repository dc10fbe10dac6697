#pragma once
// Moved to planning/registry.h (docs/architecture.md). Kept so that plugins
// written against the earlier layout still compile; new code includes planning/.
#include "planning/registry.h"
