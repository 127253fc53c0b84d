// Row-parallel loops over the machine's hardware threads, for the CPU-side passes
// (sky conversion and prefiltering, mip chains, masks, the display transform, adaptive
// sampling's verdicts, accuracy references).
#pragma once

#include <functional>

namespace terra {

// Calls fn(row) once for every row in [0, rows), spread over the hardware threads, and
// returns when all are done. fn must be safe to call concurrently for different rows.
void parallelRows(int rows, const std::function<void(int)>& fn);

}  // namespace terra
