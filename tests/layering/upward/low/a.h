#pragma once
#include "high/b.h"  // upward: low/ may include nothing
