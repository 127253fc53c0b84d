// Errors in three tiers (after pbrt-v4's ErrorExit / CHECK split):
//  1. InputError: something the user gave us is wrong. The message names the file
//     and the key or value; the CLI prints it on one line and exits with status 2.
//  2. CHECK: our own invariant broke. Prints file:line and aborts the process.
//  3. InternalError: the environment failed us (no GL context, a shader that does not
//     compile). The CLI exits with status 1. GL-side detail comes from src/gl/debug.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace terra {

class InputError : public std::runtime_error {
 public:
  // location is usually "file" or "file: key.path"; what is the complaint.
  InputError(std::string_view location, std::string_view what);
};

class InternalError : public std::runtime_error {
 public:
  explicit InternalError(const std::string& what) : std::runtime_error(what) {}
};

[[noreturn]] void checkFailed(const char* expr, const char* file, int line, const std::string& msg);

// Exit codes of the command-line front ends.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitInput = 2;

// Runs body (returning nothing, or an exit status) for a front end that has no error
// handling of its own (the bench, the viewer), mapping what it throws to one line
// "PROGRAM: what" on stderr and the status: InputError 2, anything else 1.
template <typename Body>
int exitStatusOf(const char* program, Body&& body) {
  try {
    if constexpr (std::is_void_v<decltype(body())>) {
      body();
      return kExitOk;
    } else {
      return body();
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitInternal;
  }
}

}  // namespace terra

#define TM_CHECK(expr)                                                           \
  do {                                                                           \
    if (!(expr)) ::terra::checkFailed(#expr, __FILE__, __LINE__, std::string()); \
  } while (0)
#define TM_CHECK_MSG(expr, msg)                                          \
  do {                                                                   \
    if (!(expr)) ::terra::checkFailed(#expr, __FILE__, __LINE__, (msg)); \
  } while (0)
