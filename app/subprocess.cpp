#include "subprocess.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <set>

#include "flatflight/core/assert.h"
#include "flatflight/core/errors.h"

extern char** environ;

namespace flatflight::app {

int run_program(const std::vector<std::string>& argv,
                const std::vector<std::pair<std::string, std::string>>& env) {
  FF_DEMAND(!argv.empty());
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::set<std::string> replaced;
  std::vector<std::string> added;
  for (const auto& [name, value] : env) {
    replaced.insert(name);
    added.push_back(name + "=" + value);
  }
  std::vector<char*> envp;
  for (char** e = environ; e && *e; ++e) {
    const char* eq = std::strchr(*e, '=');
    if (eq && replaced.count(std::string(*e, static_cast<std::size_t>(eq - *e)))) continue;
    envp.push_back(*e);
  }
  for (auto& a : added) envp.push_back(a.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, args[0], nullptr, nullptr, args.data(), envp.data());
  if (rc != 0) throw Error("cannot start '" + argv[0] + "': " + std::strerror(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error("waiting for '" + argv[0] + "': " + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
}

}  // namespace flatflight::app
