// peak_rss COMMAND [ARGS...]: runs the command and prints its peak resident
// memory in bytes. A process of its own, so that the command starts from this
// small image: a child forked straight from a large test process would
// report that process's memory as its own peak.
#include <cstdio>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const pid_t pid = fork();
  if (pid < 0) return 2;
  if (pid == 0) {
    if (!freopen("/dev/null", "w", stdout)) _exit(127);
    execv(argv[1], argv + 1);
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid) return 2;
  std::printf("%.0f\n", static_cast<double>(usage.ru_maxrss) * 1024.0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 2;
}
