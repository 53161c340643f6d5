#include "htetro_host/plotting.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>

extern char** environ;

namespace htetro::host {

std::string tools_dir() {
  if (const char* env = std::getenv("HTETRO_TOOLS_DIR")) {
    if (*env != '\0') return env;
  }
  return HTETRO_TOOLS_DIR_DEFAULT;
}

int run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string* error) {
  const std::string python = "/usr/bin/python3";
  const std::string path = tools_dir() + "/" + script;
  std::vector<std::string> argv_s = {python, path};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    *error = "cannot start " + python;
    return 127;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) {
    *error = "waitpid failed for " + path;
    return 127;
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  if (code != 0) *error = path + " failed with status " + std::to_string(code);
  return code;
}

}  // namespace htetro::host
