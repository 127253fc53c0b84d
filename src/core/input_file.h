// The checks every file a user names passes before it is opened, so that no input can
// hang the program or exhaust its memory: it must exist (a loop of symbolic links says
// so), be a regular file (not a folder, device, FIFO or socket: /dev/zero and
// /dev/urandom never end), and be no larger than what its kind may be. Each failure is
// an InputError naming the path.
#pragma once

#include <cstdint>
#include <string>

namespace terra {

// noun names the kind in messages: "no such <noun>", "is a folder, expected a <noun>".
// missing overrides the whole "no such ..." message where one is established.
void checkInputFile(const std::string& path, const std::string& noun, uintmax_t maxBytes,
                    const std::string& missing = "");

// The largest inputs accepted, bytes: scene files are text; images may be large
// (a 32768^2 16-bit heightmap is 2 GiB uncompressed, but its file is compressed).
inline constexpr uintmax_t kMaxSceneFileBytes = uintmax_t(64) << 20;
inline constexpr uintmax_t kMaxImageFileBytes = uintmax_t(4) << 30;
// The widest and tallest image accepted from a file, pixels: twice the largest heightmap
// a texture holds (maps beyond it are resampled to fit), and far beyond any sky.
inline constexpr int kMaxImageSide = 32768;

// Values quoted in messages are cut to this many characters, with an ellipsis.
std::string shortenForMessage(const std::string& s, size_t maxChars = 240);

}  // namespace terra
