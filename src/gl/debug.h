// GL debug output (KHR_debug, core in 4.3): errors and high-severity messages go to
// stderr; with TERRAMARCH_GL_DEBUG=1 every message does.
#pragma once

namespace terra {
void installDebugCallback();
}
