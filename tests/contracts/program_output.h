#pragma once
// A program's combined stdout and stderr, and its exit code, for the
// contract tests that run the real programs.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace formation::test {

inline std::string output_of(const std::string& command, int* code) {
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return out;
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  const int status = pclose(pipe);
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

}  // namespace formation::test
