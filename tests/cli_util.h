// Runs the built terramarch as a user would, capturing its exit status and both streams.
#pragma once

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "test_util.h"

namespace terra::test {

struct CliRun {
  int status = -1;
  std::string err;
  std::string out;
};

// env is prefixed to the command ("VAR=value"); stdin is /dev/null.
inline CliRun runCli(const std::string& args, const std::string& env = "") {
  TempDir logs;
  const std::string cmd = env + " " + std::string(TERRAMARCH_BINARY) + " " + args + " >" +
                          logs.file("out") + " 2>" + logs.file("err") + " </dev/null";
  const int raw = std::system(cmd.c_str());
  CliRun r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.err = slurp(logs.file("err"));
  r.out = slurp(logs.file("out"));
  return r;
}

inline int lineCount(const std::string& s) {
  return int(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace terra::test
