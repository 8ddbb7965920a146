#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "commands.hpp"

namespace intentguide::apps {

int execConsole(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const std::string program = (ec ? fs::path(argv[0]).parent_path() : exe.parent_path()) / "intentguide-console";
  std::vector<char*> args(argv, argv + argc);
  args[0] = const_cast<char*>(program.c_str());
  args.push_back(nullptr);
  ::execv(program.c_str(), args.data());
  std::fprintf(stderr, "intentguide: error: cannot run %s: %s\n", program.c_str(),
               std::error_code(errno, std::generic_category()).message().c_str());
  return 2;
}

}  // namespace intentguide::apps
