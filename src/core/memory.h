// The process's resident memory, for the soak runs (viewer stats, shot stats): the
// resident set from /proc/self/statm, so it counts what the GL driver and the image
// libraries hold as well as our own allocations.
#pragma once

namespace terra {

// Resident set size in MiB; 0 where /proc/self/statm cannot be read (not Linux).
double residentMebibytes();

}  // namespace terra
