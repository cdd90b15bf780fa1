// Handing a --scheduler command to the Python package (cluster.hpp).
#include "cluster.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common.hpp"

namespace swarmc_cli {

namespace {
constexpr const char* kSchedulerFlag = "--scheduler";
}

void add_scheduler_flag(CLI::App& cmd) {
  cmd.add_option(kSchedulerFlag, "run on the Dask cluster of the scheduler at ADDRESS (e.g. tcp://host:8786), "
                                 "through the swarmc Python package")
      ->type_name("ADDRESS");
}

bool on_cluster(const CLI::App& cmd) {
  const CLI::Option* flag = cmd.get_option_no_throw(kSchedulerFlag);
  return flag != nullptr && flag->count() > 0;
}

int run_on_cluster(int argc, char** argv) {
#ifdef SWARMC_PYTHON
  const std::string python = SWARMC_PYTHON;
  std::vector<char*> args = {const_cast<char*>(python.c_str()), const_cast<char*>("-m"),
                             const_cast<char*>("swarmc.cluster")};
  for (int k = 1; k < argc; ++k) args.push_back(argv[k]);
  args.push_back(nullptr);
  std::fflush(stdout);
  execv(python.c_str(), args.data());
  return fail(kFailedExit, std::string(kSchedulerFlag) + ": cannot run " + python + ": " + std::strerror(errno));
#else
  (void)argc;
  (void)argv;
  return fail(kBadInputExit, std::string(kSchedulerFlag) +
                                 ": this swarmc_cli was built without Python; install the swarmc package "
                                 "(pip install 'swarmc[dask]') and use its swarmc_cli");
#endif
}

}  // namespace swarmc_cli
