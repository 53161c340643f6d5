// `htetro`: the host command line (see htetro_host/cli.hpp).
#include <unistd.h>

#include <iostream>
#include <string>
#include <vector>

#include "htetro_host/cli.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return htetro::host::run_cli(args, std::cout, std::cerr, isatty(STDERR_FILENO) != 0);
}
