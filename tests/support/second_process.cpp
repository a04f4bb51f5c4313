// See second_process.h. The child is /proc/self/exe with --gtest_filter naming the current
// test, started with posix_spawn and the parent's environment plus the result file's name.
#include "halogen/testing/second_process.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

extern char** environ;

namespace halogen::testing {
namespace {
constexpr const char* kResultVariable = "HALOGEN_SECOND_PROCESS_RESULT";
}

bool in_second_process() {
  const char* path = std::getenv(kResultVariable);
  return path != nullptr && *path != '\0';
}

std::string result_of_a_second_process(const std::string& result, const std::string& env) {
  if (in_second_process()) {
    std::ofstream(std::getenv(kResultVariable), std::ios::binary | std::ios::trunc) << result;
    return result;
  }
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test = std::string(info->test_suite_name()) + "." + info->name();
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("halogen_second_process." + std::to_string(::getpid()) + "." + test);
  std::filesystem::remove(file);
  std::vector<std::string> strings;
  for (char** e = environ; *e != nullptr; ++e)
    if (std::strncmp(*e, kResultVariable, std::strlen(kResultVariable)) != 0) strings.emplace_back(*e);
  strings.push_back(std::string(kResultVariable) + "=" + file.string());
  if (!env.empty()) strings.push_back(env);
  std::vector<char*> envp;
  for (std::string& s : strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::string exe = "/proc/self/exe", filter = "--gtest_filter=" + test;
  char* argv[] = {exe.data(), filter.data(), nullptr};
  pid_t child = 0;
  if (const int err = posix_spawn(&child, exe.c_str(), nullptr, nullptr, argv, envp.data()); err != 0) {
    ADD_FAILURE() << "could not start the second process: " << std::strerror(err);
    return "";
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
  }
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const bool got = in.is_open();
  std::filesystem::remove(file);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    ADD_FAILURE() << "the second process running " << test << " failed (status " << status << ")";
    return "";
  }
  if (!got) {
    ADD_FAILURE() << "the second process running " << test << " passed no result";
    return "";
  }
  return text.str();
}

}  // namespace halogen::testing
