// The shell quoting every written command line goes through (Slurm job
// scripts, the QEMU run of `hstbench embedded`): the shell gives back the
// very text, whatever it holds.
#include "core/text.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace hst {
namespace {

std::string echoed_by_the_shell(const std::string& text) {
  const std::string command = "printf '%s' " + shell_quoted(text);
  std::FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  for (int ch; pipe && (ch = std::fgetc(pipe)) != EOF;) out.push_back(static_cast<char>(ch));
  if (pipe) pclose(pipe);
  return out;
}

TEST(ShellQuoted, TheShellGivesBackTheVeryText) {
  EXPECT_EQ(shell_quoted("a b"), "'a b'");
  EXPECT_EQ(shell_quoted("it's"), "'it'\\''s'");
  for (const std::string text : {"plain", "two words", "it's", "''", "$HOME `date` \"x\"; rm -rf",
                                 "back\\slash", "new\nline", ""}) {
    EXPECT_EQ(echoed_by_the_shell(text), text) << text;
  }
}

}  // namespace
}  // namespace hst
