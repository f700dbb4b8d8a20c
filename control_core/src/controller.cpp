// Placeholder translation unit until the control tick lands (issue 3).
#include "wmm/core/types.hpp"
